#version 330 core
// Tetrahedra of the sub-volumes (§4.1): the interpolated quantity Q at each vertex
// (E_perp exp(-c l) x visibility, times beta(alpha) when phase_at = "vertex"), the
// tetrahedron's gradient of it (4 bands), its volume's mean beam direction and the
// sub-volume's reference distance t0. A face two tetrahedra share is one face with Q = 0 and
// the gradients' difference (src/underwater/shafts.rs).
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 radiance;
layout(location = 2) in vec4 grad_x;
layout(location = 3) in vec4 grad_y;
layout(location = 4) in vec4 grad_z;
layout(location = 5) in vec4 beam_t0;
uniform mat4 view_projection;
out vec3 world;
out vec4 l;
flat out vec4 gx;
flat out vec4 gy;
flat out vec4 gz;
flat out vec4 beam;
void main() {
    world = position;
    l = radiance;
    gx = grad_x;
    gy = grad_y;
    gz = grad_z;
    beam = beam_t0;
    gl_Position = view_projection * vec4(position, 1.0);
}
