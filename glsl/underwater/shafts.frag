#version 330 core
// Light shafts by front/back faces (src/underwater/shafts.rs): along a viewing ray the
// interpolant in a tetrahedron is linear in t, Q(t) = Q_face + (g . d)(t - t_face), so
// F(t) = Q(t) t - (g . d) t^2 / 2 is an antiderivative and the chord's integral is
// F(t_back) - F(t_front): back faces add +F, front faces add -F. Both are clamped at the
// scene's distance t_s (objects and floor end the shafts). phase_at = 0 ("fragment"): F is
// multiplied by beta(alpha), alpha the angle between the volume's mean beam direction and the
// direction to the eye -d, constant along the chord (src/underwater/phase_table.rs).
in vec3 world;
in vec4 l;
flat in vec4 gx;
flat in vec4 gy;
flat in vec4 gz;
flat in vec3 beam;
uniform sampler2D gbuffer;
uniform sampler2D phase_table;   // 1 x N: beta(alpha_i), alpha_i = pi (i / (N - 1))^2, 4 bands
uniform int phase_at;            // 0: per fragment, 1: at the vertices (the thesis)
out vec4 colour;

const float PI = 3.14159265358979;

// Mirrors PhaseTable::lookup: linear between the two texels around sqrt(alpha / pi) (N - 1).
vec4 beta(vec3 r, vec3 to_eye) {
    float alpha = atan(length(cross(r, to_eye)), dot(r, to_eye));
    int n = textureSize(phase_table, 0).x;
    float x = sqrt(clamp(alpha, 0.0, PI) / PI) * float(n - 1);
    int i = min(int(floor(x)), n - 2);
    float f = x - float(i);
    return mix(texelFetch(phase_table, ivec2(i, 0), 0), texelFetch(phase_table, ivec2(i + 1, 0), 0), f);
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
    vec4 f = lt * t - 0.5 * gd * t * t;
    if (phase_at == 0) f *= beta(normalize(beam), -d);
    colour = gl_FrontFacing ? -f : f;
}
