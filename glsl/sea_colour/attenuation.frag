#version 330 core
// The attenuation map of plane k, with the view-ray quadrature folded in: the slab of the view
// ray that plane k stands for, [s_top, s_bot] (from the surface or the plane above, to the
// plane below or the floor), weighted by exp(-c s), assuming the source falls off inside the
// slab like the sun's beam does, exp(-c_j (s - s_k)) with c_j = c mu_v / mu_s, and is held at
// its z = 0 value where a crest lifts the ray above the mean surface (s < s_0 = V.z / mu_v;
// depth is max(0, -z), as in model.rs):
//   G'_k = integral_{s_top}^{s_bot} exp(-c s - c_j (max(s, s_0) - s_k)) ds     (0 below the floor)
// With a thin slab this is exp(-c z_k sec theta_ji) ds, Eq. (1)'s G(z_k). Each piece is
// evaluated as one exponential of its combined exponent, so that no factor grows on its own:
// the planes are at most c_min dz = 0.1 thick (maps.rs), which bounds c_j (s_k - s_top).
flat in int tile;
flat in int sub;
uniform ivec2 tiles;
uniform int plane_count;
uniform vec4 attenuation;        // c per band
uniform float source_decay;      // mu_v-independent part: 1 / mu_s of the sun's beam (0: none)
out vec4 result;

// integral_0^len exp(-k u) du, per band (k >= 0; len may be 1e30, the deep-water tail).
vec4 exp_integral(vec4 k, float len) {
    vec4 r;
    for (int i = 0; i < 4; ++i) {
        float x = k[i] * len;
        r[i] = x < 1e-4 ? len * (1.0 - 0.5 * x) : (1.0 - exp(-x)) / k[i];
    }
    return r;
}

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy) - ivec2(tile % tiles.x, tile / tiles.x) * grid;
    vec3 p; vec3 t; float s;
    if (!sample_point(tile, texel, p, t, s)) { result = vec4(0.0); return; }
    vec4 o = texelFetch(sample_origin, texel, 0);
    float per_depth = 1.0 / -t.z;                 // path length per metre of depth
    float s_top = tile == 0 ? 0.0 : max(0.0, s - 0.5 * plane_spacing * per_depth);
    float s_bot = tile == plane_count - 1 ? 1e30 : s + 0.5 * plane_spacing * per_depth;
    // The floor ends the ray: a plane whose sample point lies below it contributes nothing,
    // and the last plane above it takes the water down to the floor.
    if (s >= o.w) { result = vec4(0.0); return; }
    if (s + plane_spacing * per_depth >= o.w) s_bot = o.w;
    if (s_top >= s_bot) { result = vec4(0.0); return; }
    vec4 cj = attenuation * source_decay * -t.z;
    float s0 = max(0.0, o.z * per_depth);
    result = vec4(0.0);
    // Above the mean surface: the source at its z = 0 value.
    float a = min(s_bot, s0);
    if (a > s_top) {
        result += exp(min(-attenuation * s_top + cj * (s - s0), vec4(80.0))) * exp_integral(attenuation, a - s_top);
    }
    // Under it: the source falling off like the sun's beam.
    float b = max(s_top, s0);
    if (s_bot > b) {
        vec4 k = attenuation + cj;
        float len = s_bot >= 1e29 ? 1e30 : s_bot - b;
        result += exp(min(-attenuation * b - cj * (b - s), vec4(80.0))) * exp_integral(k, len);
    }
}
