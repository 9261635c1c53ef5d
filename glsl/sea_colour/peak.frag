#version 330 core
// The forward peak of Eq. (1)'s second scattering, integrated analytically: within the cone
// of PEAK_CONE about the direction to the eye v = -t the arriving light L1 is taken at v itself,
//   J2_peak = B_cone * L1(P_k, v),  B_cone = integral of beta over the cone,
//   L1(P_k, v) = sum_j beta(w_j . v) E_j F(z_k, mu_j, v.z, L)   (model::l1_path_integral)
// with L the path back along -v to the floor. The VSF map's cells integrate the rest of beta.
// And the sun's light scattered twice over the rest of the sphere, Eq. (1)'s sum over the
// cells for the sun integrated cell by cell with beta (tables::sun_plane_table), looked up by
// the direction to the eye and the floor's height above the plane straight below P_k.
// Added into the same accumulation target as Eq. (1) with (ONE, ONE).
flat in int tile;
flat in int sub;
uniform ivec2 tiles;
uniform sampler2D beams;
uniform int beam_count;
uniform vec4 attenuation;
uniform vec4 peak_b;             // B_cone per band
uniform sampler2D sun_plane;     // J2_sun per band: row k*nv + j, column level*nv + i
uniform vec4 sun_plane_size;     // (nv, V_RADIUS, floor levels H, length scale)
out vec4 result;

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy) - ivec2(tile % tiles.x, tile / tiles.x) * grid;
    vec3 p; vec3 t; float s;
    if (!sample_point(tile, texel, p, t, s) || below_floor(texel, s)) { result = vec4(0.0); return; }
    vec3 v = -t;
    float z = plane_depth(tile);
    float len = floor_hit(p, t);     // backward along -v = t, down to the floor
    vec4 l1 = vec4(0.0);
    for (int j = 0; j < beam_count; ++j) {
        vec4 b = texelFetch(beams, ivec2(j, 0), 0);
        vec4 e = texelFetch(beams, ivec2(j, 1), 0);
        vec4 f = vec4(path_integral(attenuation.x, z, b.w, v.z, len), path_integral(attenuation.y, z, b.w, v.z, len),
                      path_integral(attenuation.z, z, b.w, v.z, len), path_integral(attenuation.w, z, b.w, v.z, len));
        l1 += vsf(dot(b.xyz, v)) * e * f;
    }
    // The sun's table: bilinear in v.xy within a block, linear between the floor's levels.
    float nv = sun_plane_size.x;
    vec2 f = clamp((v.xy + sun_plane_size.y) / (2.0 * sun_plane_size.y) * (nv - 1.0), vec2(0.0), vec2(nv - 1.0));
    float levels = sun_plane_size.z;
    float h = floor_kind == 0 ? 1e30 : floor_depth(p.xy) - z;
    float u = h >= 1e29 ? 1.0 : max(h, 0.0) / (max(h, 0.0) + sun_plane_size.w);
    float x = levels > 1.5 ? u * (levels - 1.0) : 0.0;
    float l0 = min(floor(x), max(levels - 2.0, 0.0));
    vec2 size = vec2(textureSize(sun_plane, 0));
    float row = (float(tile) * nv + f.y + 0.5) / size.y;
    vec4 a = texture(sun_plane, vec2((l0 * nv + f.x + 0.5) / size.x, row));
    vec4 b = levels > 1.5 ? texture(sun_plane, vec2(((l0 + 1.0) * nv + f.x + 0.5) / size.x, row)) : a;
    result = peak_b * l1 + mix(a, b, clamp(x - l0, 0.0, 1.0));
}
