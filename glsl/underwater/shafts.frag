#version 330 core
// Light shafts by front/back faces (src/underwater/shafts.rs): along a viewing ray the
// interpolant in a tetrahedron is linear in t, Q(t) = Q_face + (g . d)(t - t_face), so
// F(t) = Q(t) (t - t0) - (g . d) (t - t0)^2 / 2 is an antiderivative for any t0 common to a
// tetrahedron's faces along the ray (below: terms of its size, not its distance) and the
// chord's integral is
// F(t_back) - F(t_front): back faces add +F, front faces add -F. Both are clamped at the
// scene's distance t_s (objects and floor end the shafts). phase_at = 0 ("fragment"): F is
// multiplied by beta(alpha), alpha the angle between the volume's mean beam direction and the
// direction to the eye -d, constant along the chord (src/underwater/phase_table.rs).
in vec3 world;
in vec4 l;
flat in vec4 gx;
flat in vec4 gy;
flat in vec4 gz;
flat in vec4 beam;
uniform sampler2D gbuffer;
uniform sampler2D phase_table;   // 1 x N: beta(alpha_i), alpha_i = pi (i / (N - 1))^2, 4 bands
uniform int phase_at;            // 0: per fragment, 1: at the vertices (the thesis)
out vec4 colour;

// Mirrors PhaseTable::lookup: linear between the two texels around u (N - 1) (one filtered
// fetch), where u = sqrt(sin(alpha / 2)) = sqrt(|r - to_eye| / 2) for unit r and to_eye (no atan, no acos:
// |r - to_eye| keeps its absolute precision at the forward peak).
vec4 beta(vec3 r, vec3 to_eye) {
    float n = float(textureSize(phase_table, 0).x);
    float x = sqrt(0.5 * length(r - to_eye)) * (n - 1.0);
    return texture(phase_table, vec2((x + 0.5) / n, 0.5));
}

void main() {
    vec3 o, d;
    camera_ray(o, d);
    float t = dot(world - o, d);
    vec4 gd = gx * d.x + gy * d.y + gz * d.z;
    vec4 lt = l;
    float ts = texelFetch(gbuffer, ivec2(gl_FragCoord.xy), 0).w;
    if (ts > 0.0 && t > ts) {
        lt += gd * (ts - t);
        t = ts;
    }
    // t0: the sub-volume's (beam.w, 0 for one the near plane clips), or t_s where the scene
    // lies nearer (the same for every face of a tetrahedron along this ray): then faces beyond
    // t_s give F(t_s) = 0 exactly instead of terms extrapolated to t_s that must cancel.
    float t0 = ts > 0.0 ? min(ts, beam.w) : beam.w;
    float u = t - t0;
    vec4 f = lt * u - 0.5 * gd * u * u;
    if (phase_at == 0) f *= beta(beam.xyz, -d);
    colour = gl_FrontFacing ? -f : f;
}
