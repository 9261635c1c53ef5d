#version 330 core
// Tetrahedra of the sub-volumes (§4.1): the interpolated quantity Q at each vertex
// (E_perp exp(-c l) x visibility, times beta(alpha) when phase_at = "vertex"), its slope
// toward the vertex g . (x - eye) (g the tetrahedron's gradient of Q, 4 bands; interpolated,
// it gives g . d = slope / t exactly), its volume's mean beam direction and the sub-volume's
// reference distance t0. A face two tetrahedra of one sub-volume share is one face with Q = 0
// and the gradients' difference (src/underwater/shafts/).
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 radiance;
layout(location = 2) in vec4 slope_in;
layout(location = 3) in vec4 beam_t0;
uniform mat4 view_projection;
out vec3 world;
out vec4 l;
out vec4 slope;
flat out vec4 beam;
void main() {
    world = position;
    l = radiance;
    slope = slope_in;
    beam = beam_t0;
    gl_Position = view_projection * vec4(position, 1.0);
}
