#version 330 core
// --dump-caustics (src/underwater/planes.rs, dump.rs): one volume cross-section on a sample plane, seen
// orthographically from above; E_h at its corners (4 bands), interpolated by the rasteriser.
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 e_h;
uniform mat4 projection;
out vec4 e;
void main() {
    e = e_h;
    gl_Position = projection * vec4(position, 1.0);
}
