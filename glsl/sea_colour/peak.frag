#version 330 core
// The forward peak of Eq. (1)'s second scattering, integrated analytically: within the cone
// of PEAK_CONE about the direction to the eye v = -t the arriving light L1 is taken at v itself,
//   J2_peak = B_cone * L1(P_k, v),  B_cone = integral of beta over the cone,
//   L1(P_k, v) = sum_j beta(w_j . v) E_j F(z_k, mu_j, v.z, L)   (model::l1_path_integral)
// with L the path back along -v to the floor. The VSF map's cells integrate the rest of beta.
// Added into the same accumulation target as Eq. (1) with (ONE, ONE).
flat in int tile;
flat in int sub;
uniform ivec2 tiles;
uniform sampler2D beams;
uniform int beam_count;
uniform vec4 attenuation;
uniform vec4 peak_b;             // B_cone per band
out vec4 result;

vec4 path_integral(vec4 c, float z0, float mu, float w, float len) {
    vec4 kappa = c * (1.0 + w / mu);
    vec4 head = exp(-c * z0 / mu);
    vec4 r;
    for (int i = 0; i < 4; ++i) {
        float k = kappa[i];
        if (abs(k) < 1e-7) r[i] = head[i] * len;
        else if (len >= 1e29) r[i] = k > 0.0 ? head[i] / k : 0.0;
        else r[i] = head[i] * (1.0 - exp(-k * len)) / k;
    }
    return r;
}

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
        l1 += vsf(dot(b.xyz, v)) * e * path_integral(attenuation, z, b.w, v.z, len);
    }
    result = peak_b * l1;
}
