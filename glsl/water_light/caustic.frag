#version 330 core
// Figure 7 step 3: a front face of the sub-volume in front of the object point P (where the
// back face lay behind it) adds the irradiance on P. The stencil decides which pixels the
// sub-volume lights; the value is the illumination-volume model evaluated exactly at P (as
// reference::underwater::volume_caustics does), not at the face: at P's depth z the volume's
// cross-section has corners x_v = o_v + r_v (z - o_v.z) / r_v.z (flat terms of caustic.vert),
// P's barycentric weights in it are lambda_v = A(P, x_v+1, x_v+2) / A (signed horizontal areas;
// P outside, some lambda_v < 0: no light), and
//   E_perp(P) = sum_v lambda_v K_v exp(-c l_v) / max(|A|, A_min),
// l_v = max(0, (z - o_v.z) / r_v.z) the path length along ray v from the surface, the ray
// r = sum_v lambda_v r_v; added: E_perp(P) x max(0, -r . n_P) x the shadow-map visibility of P.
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
out vec4 colour;

// Signed horizontal area of the triangle (a, b, c), as illumination::signed_area_xy.
float area_xy(vec2 a, vec2 b, vec2 c) {
    vec2 u = b - a, v = c - a;
    return 0.5 * (u.x * v.y - u.y * v.x);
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
    vec4 k = vec4(0.0);
    vec3 r = vec3(0.0);
    for (int v = 0; v < 3; v++) {
        k += lam[v] * vol_flux[v] * exp(-attenuation * l[v]);
        r += lam[v] * vol_ray[v];
    }
    vec4 e_p = k / max(abs(a), vol_area_min);
    float cos_l = max(0.0, -dot(normalize(r), g.xyz));
    vec4 c = shadow_matrix * vec4(p, 1.0);
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    float vis = 1.0;
    if (all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)))) {
        vis = dot(light_dir, p) > texture(shadow_map, uv).r + shadow_bias ? 0.0 : 1.0;
    }
    colour = e_p * cos_l * vis;
}
