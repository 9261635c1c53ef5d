#version 330 core
// Single scattering at each sample point toward the eye (before attenuation to the surface):
//   J1(P_k) = sum_j beta(w_j . -t) E_j exp(-c z_k / mu_j)
// over the beams in the water (the sun and the sky patches, src/sea_colour/model.rs).
flat in int tile;
flat in int sub;
uniform ivec2 tiles;
uniform sampler2D beams;         // column j: row 0 (dir.xyz, mu), row 1 E per band
uniform int beam_count;
uniform vec4 attenuation;        // c per band
out vec4 result;
void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy) - ivec2(tile % tiles.x, tile / tiles.x) * grid;
    vec3 p; vec3 t; float s;
    if (!sample_point(tile, texel, p, t, s) || below_floor(texel, s)) { result = vec4(0.0); return; }
    float z = plane_depth(tile);
    vec4 j1 = vec4(0.0);
    for (int j = 0; j < beam_count; ++j) {
        vec4 b = texelFetch(beams, ivec2(j, 0), 0);
        vec4 e = texelFetch(beams, ivec2(j, 1), 0);
        j1 += vsf(dot(b.xyz, -t)) * e * exp(-attenuation * z / b.w);
    }
    result = j1;
}
