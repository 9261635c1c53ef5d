#version 330 core
// Eq. (1), one direction m per instance, added into the accumulation target by blending:
//   luminance map  L1(z_k, w_m) from the precomputed table, by path length back to the surface
//                  or |P_k Q_P|: the radiance arriving along w_m (CORRECTED 0, the thesis), or
//                  the sky's averaged over cell m (CORRECTED 1; the sun's is in peak.frag)
//   VSF map        CORRECTED 0: beta(alpha'(w_m)) dOmega_m at this sample point's direction to
//                  the eye v = -t, dOmega_m = sin(theta_m) dtheta dphi;
//                  CORRECTED 1: beta integrated over cell m (precomputed table over v); the
//                  sun's light is integrated with it over the cells in a table (peak.frag)
//   output         their product (mode 0), or either map alone for --dump-maps (1, 2)
flat in int tile;
flat in int plane;
flat in int row;
flat in vec4 dir;
flat in vec4 flat_luminance;
uniform ivec2 tiles;
uniform int mode;
uniform vec2 flat_floor;
uniform sampler2D l1_table;
uniform vec4 l1_size;
#if CORRECTED
uniform sampler2D cell_vsf;      // integral of beta over cell m, by v.xy: row m*nv + j, column i
uniform vec2 cell_vsf_size;      // (nv, V_RADIUS)
#endif
uniform sampler2D floor_table;   // |P_k Q_P| on a grid over each plane: row k*n_d + m, column gy*G + gx
uniform vec4 floor_grid;         // (G, min x, min y, 0)
uniform vec4 floor_extent;       // (max x, max y, 0, 0)
out vec4 result;

// |P Q_P|: bilinear in the plane grid, clamped to its texel centres.
float floor_distance(vec2 xy) {
    float g = floor_grid.x;
    vec2 f = (xy - floor_grid.yz) / (floor_extent.xy - floor_grid.yz) * (g - 1.0);
    f = clamp(f, vec2(0.0), vec2(g - 1.0));
    ivec2 i0 = ivec2(min(floor(f), vec2(g - 2.0)));
    vec2 w = f - vec2(i0);
    int gi = int(g);
    float a = texelFetch(floor_table, ivec2(i0.y * gi + i0.x, row), 0).r;
    float b = texelFetch(floor_table, ivec2(i0.y * gi + i0.x + 1, row), 0).r;
    float c = texelFetch(floor_table, ivec2((i0.y + 1) * gi + i0.x, row), 0).r;
    float d = texelFetch(floor_table, ivec2((i0.y + 1) * gi + i0.x + 1, row), 0).r;
    return mix(mix(a, b, w.x), mix(c, d, w.x), w.y);
}

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy) - ivec2(tile % tiles.x, tile / tiles.x) * grid;
    vec4 td = texelFetch(sample_dir, texel, 0);
    vec3 t = td.xyz;
    if (td.w < 0.5 || t.z >= -1e-6) { result = vec4(0.0); return; }
    vec3 p; float s;
    sample_point(plane, texel, p, t, s);
    if (below_floor(texel, s)) { result = vec4(0.0); return; }
    vec4 lum = flat_luminance;
    if (flat_floor.x < 0.5) {
        // A sloping floor: the path length back along -w depends on where the sample point is.
        float len = dir.z < 0.0 ? plane_depth(plane) / -dir.z : floor_distance(p.xy);
        float u = len >= 1e29 ? 1.0 : len / (len + l1_size.z);
        lum = texture(l1_table, vec2((u * (l1_size.x - 1.0) + 0.5) / l1_size.x, (float(row) + 0.5) / l1_size.y));
    }
#if CORRECTED
    // The VSF map: beta integrated over direction cell m, bilinear in v = -t within cell m's block.
    float nv = cell_vsf_size.x;
    vec2 f = clamp((-t.xy + cell_vsf_size.y) / (2.0 * cell_vsf_size.y) * (nv - 1.0), vec2(0.0), vec2(nv - 1.0));
    int m = row - plane * int(l1_size.w);
    vec4 beta = texture(cell_vsf, vec2((f.x + 0.5) / nv, (float(m) * nv + f.y + 0.5) / (nv * l1_size.w)));
    vec4 product = lum * beta;
#else
    // The VSF map: beta at the angle between w_m and the way to the eye, times dOmega_m.
    vec4 beta = vsf(dot(dir.xyz, -t)) * (2.0 * PI * (1.0 - cos(dir.w)));
    vec4 product = lum * beta;
#endif
    result = mode == 1 ? lum : (mode == 2 ? beta : product);
}
