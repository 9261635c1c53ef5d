#version 330 core
// Light shafts by front/back faces (src/underwater/shafts/): along a viewing ray the
// interpolant in a tetrahedron is linear in t, Q(t) = Q_face + (g . d)(t - t_face), so
// F(t) = Q(t) (t - t0) - (g . d) (t - t0)^2 / 2 is an antiderivative for any t0 common to a
// tetrahedron's faces along the ray (shafts_common.glsl: terms of its size, not its distance)
// and the chord's integral is F(t_back) - F(t_front): back faces add +F, front faces add -F.
// Both are clamped at the scene's distance t_s (objects and floor end the shafts).
// phase_at = 0 ("fragment"): F is multiplied by beta(alpha), alpha the angle between the
// volume's mean beam direction and the direction to the eye -d, constant along the chord
// (src/underwater/phase_table.rs).
in vec3 world;
in vec4 l;
in vec4 slope;
flat in vec4 beam;
out vec4 colour;

void main() {
    vec3 o, d;
    camera_ray(o, d);
    vec4 f = antiderivative(l, slope, beam, dot(world - o, d), scene_distance(), d);
    colour = gl_FrontFacing ? -f : f;
}
