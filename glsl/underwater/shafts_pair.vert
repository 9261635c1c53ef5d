#version 330 core
// A face two sub-volumes of neighbouring illumination volumes share (one slab), drawn once
// (src/underwater/shafts/geometry.rs, tetra_geometry): per vertex Q and its slope g . (x - eye) for
// both tetrahedra A (the face is wound outward of A) and B, and per face (flat) their mean
// beam directions and t0.
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 radiance_a;
layout(location = 2) in vec4 slope_a_in;
layout(location = 3) in vec4 beam_t0_a;
layout(location = 4) in vec4 radiance_b;
layout(location = 5) in vec4 slope_b_in;
layout(location = 6) in vec4 beam_t0_b;
uniform mat4 view_projection;
out vec3 world;
out vec4 la;
out vec4 slope_a;
out vec4 lb;
out vec4 slope_b;
flat out vec4 beam_a;
flat out vec4 beam_b;
void main() {
    world = position;
    la = radiance_a;
    slope_a = slope_a_in;
    lb = radiance_b;
    slope_b = slope_b_in;
    beam_a = beam_t0_a;
    beam_b = beam_t0_b;
    gl_Position = view_projection * vec4(position, 1.0);
}
