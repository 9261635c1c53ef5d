#version 330 core
// A face between tetrahedra A and B of two neighbouring sub-volumes, drawn once: a ray
// crossing it from B into A adds -F_A + F_B (it enters A, leaves B), the other way
// +F_A - F_B; each F with its own Q, slope, beta and t0 (shafts_common.glsl).
in vec3 world;
in vec4 la;
in vec4 slope_a;
in vec4 lb;
in vec4 slope_b;
flat in vec4 beam_a;
flat in vec4 beam_b;
out vec4 colour;

void main() {
    vec3 o, d;
    camera_ray(o, d);
    float t = dot(world - o, d);
    float ts = scene_distance();
    vec4 f = antiderivative(la, slope_a, beam_a, t, ts, d) - antiderivative(lb, slope_b, beam_b, t, ts, d);
    colour = gl_FrontFacing ? -f : f;
}
