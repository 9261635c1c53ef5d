#version 330 core
// The camera's view of objects and the water surface (§5): world-space triangles with vertex
// normals and a per-vertex albedo.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in float albedo;
uniform mat4 view_projection;
out vec3 world;
out vec3 nrm;
out float alb;
void main() {
    world = position;
    nrm = normal;
    alb = albedo;
    gl_Position = view_projection * vec4(position, 1.0);
}
