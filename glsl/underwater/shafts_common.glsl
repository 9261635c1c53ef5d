// The antiderivative F(t) of one tetrahedron's interpolant along this fragment's viewing ray
// (src/underwater/shafts/), shared by shafts.frag and shafts_pair.frag.
uniform sampler2D gbuffer;
uniform sampler2D phase_table;   // 1 x N: beta(alpha_i), sin(alpha_i / 2) = (i / (N - 1))^2, 4 bands
uniform int phase_at;            // 0: per fragment, 1: at the vertices (the thesis)

// Mirrors PhaseTable::lookup: linear between the two texels around u (N - 1) (one filtered
// fetch), where u = sqrt(sin(alpha / 2)) = sqrt(|r - to_eye| / 2) for unit r and to_eye (no atan, no acos:
// |r - to_eye| keeps its absolute precision at the forward peak).
vec4 beta(vec3 r, vec3 to_eye) {
    float n = float(textureSize(phase_table, 0).x);
    float x = sqrt(0.5 * length(r - to_eye)) * (n - 1.0);
    return texture(phase_table, vec2((x + 0.5) / n, 0.5));
}

// The scene's distance t_s along this pixel's ray (0: no object or floor).
float scene_distance() {
    return texelFetch(gbuffer, ivec2(gl_FragCoord.xy), 0).w;
}

// F(t) = Q(t) (t - t0) - (g . d) (t - t0)^2 / 2 of a tetrahedron with interpolated Q = q and
// slope = g . (x - eye) at the fragment's point x, distance t (g . d = slope / t; for an
// orthographic camera slope is g . d itself), and beam = (mean beam direction, t0 of its
// sub-volume), clamped at the scene's distance ts; times beta(alpha) for phase_at = 0.
// t0: the sub-volume's (beam.w, 0 for one the near plane clips), or t_s where the scene lies
// nearer (the same for every face of a tetrahedron along this ray): then faces beyond t_s give
// F(t_s) = 0 exactly instead of terms extrapolated to t_s that must cancel.
vec4 antiderivative(vec4 q, vec4 slope, vec4 beam, float t, float ts, vec3 d) {
    vec4 gd = cam_ortho == 1 ? slope : slope / t;
    if (ts > 0.0 && t > ts) {
        q += gd * (ts - t);
        t = ts;
    }
    float t0 = ts > 0.0 ? min(ts, beam.w) : beam.w;
    float u = t - t0;
    vec4 f = q * u - 0.5 * gd * u * u;
    if (phase_at == 0) f *= beta(beam.xyz, -d);
    return f;
}
