#version 330 core
// Figure 7 step 3: a front face of the sub-volume in front of the object point P (where the
// back face lay behind it) adds the irradiance on P. The stencil decides which pixels the
// sub-volume lights; the value is the illumination-volume model evaluated at P (as
// reference::underwater::volume_caustics does), not at the face: at P's depth z the volume's
// cross-section has corners x_v = o_v + r_v (z - o_v.z) / r_v.z (flat terms of caustic.vert),
// P's barycentric weights in it are lambda_v = A(P, x_v+1, x_v+2) / A (signed horizontal areas;
// P outside, some lambda_v < 0: no light), l_v = max(0, (z - o_v.z) / r_v.z) the path length
// along ray v from the surface, the ray r = sum_v lambda_v r_v. The irradiance, by the method
// (src/water_light/caustics.rs, "Shading at P"):
//   exact_section = 1 (corrected): the cross-section at z itself, which conserves the flux at
//     any depth: E_perp(P) = sum_v lambda_v K_v exp(-c l_v) / max(|A(z)|, A_min);
//   exact_section = 0 (thesis, §4.2 "computed at the sub-volume's vertices and interpolated"):
//     the six corners' E_perp,v = K_v exp(-c l_v) / max(|A|, A_min) on the slab's top and
//     bottom levels, interpolated linearly through the sub-volume: lambda_v across, the
//     fraction t_v of the way down corner v's edge along it.
// Added: E_perp(P) x max(0, -r . n_P) x the shadow-map visibility of P.
// n_P and P come from the G-buffer. P counts only in the slab whose height range (top, bottom]
// (vol_levels) holds it: the faces on a sample plane are moved out of the slab a little
// (src/water_light/caustics.rs, OVERLAP), so that a surface on the plane is found by both slabs' stencils,
// and this test gives it to one.
in vec3 world;
in vec3 ray;
in vec4 e;
flat in vec3 vol_origin[3];
flat in vec3 vol_ray[3];
flat in vec4 vol_flux[3];
flat in float vol_area_min;
flat in vec2 vol_levels;     // z of the slab's top and bottom planes
uniform sampler2D gbuffer;
uniform sampler2D shadow_map;
uniform mat4 shadow_matrix;
uniform vec3 light_dir;
uniform float shadow_bias;
uniform vec4 attenuation;    // c per band, m^-1
uniform int exact_section;   // 1: the cross-section at P's depth (corrected); 0: the corners interpolated (thesis)
out vec4 colour;

// Signed horizontal area of the triangle (a, b, c), as illumination::signed_area_xy.
float area_xy(vec2 a, vec2 b, vec2 c) {
    vec2 u = b - a, v = c - a;
    return 0.5 * (u.x * v.y - u.y * v.x);
}

// The thesis's corner intensities at height z_level (the slab's top or bottom level; the
// surface itself for the first slab's top, no_plane): E_perp,v = K_v exp(-c l_v) / max(|A|,
// A_min) with A the level's cross-section; and in `z_v` the height of each corner there.
// As water_light::caustics::SlabTerms::level_e_perp.
void level_e_perp(float z_level, bool no_plane, out vec4 e_v[3], out float z_v[3]) {
    vec2 x[3];
    float l[3];
    for (int v = 0; v < 3; v++) {
        float s = no_plane ? 0.0 : (z_level - vol_origin[v].z) / vol_ray[v].z;
        x[v] = vol_origin[v].xy + vol_ray[v].xy * s;
        l[v] = max(s, 0.0);
        z_v[v] = no_plane ? vol_origin[v].z : z_level;
    }
    float a = max(abs(area_xy(x[0], x[1], x[2])), vol_area_min);
    for (int v = 0; v < 3; v++) e_v[v] = vol_flux[v] * exp(-attenuation * l[v]) / a;
}

void main() {
    vec4 g = texelFetch(gbuffer, ivec2(gl_FragCoord.xy), 0);
    if (g.w <= 0.0) {
        colour = vec4(0.0);
        return;
    }
    vec3 o, d;
    camera_ray(o, d);
    vec3 p = o + d * g.w;
    // P's slab: between the planes, the top one excluded (each P belongs to one slab).
    float side = sign(vol_levels.y - vol_levels.x);
    if (!(side * p.z > side * vol_levels.x && side * p.z <= side * vol_levels.y)) {
        colour = vec4(0.0);
        return;
    }
    vec2 x[3];
    float l[3];
    for (int v = 0; v < 3; v++) {
        float s = (p.z - vol_origin[v].z) / vol_ray[v].z;
        x[v] = vol_origin[v].xy + vol_ray[v].xy * s;
        l[v] = max(s, 0.0);
    }
    float a = area_xy(x[0], x[1], x[2]);
    vec3 lam = vec3(area_xy(p.xy, x[1], x[2]), area_xy(p.xy, x[2], x[0]), area_xy(p.xy, x[0], x[1])) / a;
    if (a == 0.0 || any(lessThan(lam, vec3(0.0)))) {
        colour = vec4(0.0);
        return;
    }
    vec3 r = vec3(0.0);
    for (int v = 0; v < 3; v++) r += lam[v] * vol_ray[v];
    vec4 e_p = vec4(0.0);
    if (exact_section != 0) {
        for (int v = 0; v < 3; v++) e_p += lam[v] * vol_flux[v] * exp(-attenuation * l[v]);
        e_p /= max(abs(a), vol_area_min);
    } else {
        vec4 e_top[3], e_bottom[3];
        float z_top[3], z_bottom[3];
        level_e_perp(vol_levels.x, abs(vol_levels.x) >= 1e29, e_top, z_top);
        level_e_perp(vol_levels.y, false, e_bottom, z_bottom);
        for (int v = 0; v < 3; v++) {
            float t = clamp((p.z - z_top[v]) / (z_bottom[v] - z_top[v]), 0.0, 1.0);
            e_p += lam[v] * mix(e_top[v], e_bottom[v], t);
        }
    }
    float cos_l = max(0.0, -dot(normalize(r), g.xyz));
    vec4 c = shadow_matrix * vec4(p, 1.0);
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    float vis = 1.0;
    if (all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)))) {
        vis = dot(light_dir, p) > texture(shadow_map, uv).r + shadow_bias ? 0.0 : 1.0;
    }
    colour = e_p * cos_l * vis;
}
