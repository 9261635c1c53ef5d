#version 330 core
// The water surface seen from above (§5): at every grid point P_S the viewing ray is refracted
// (index n_path, the band mean) at the vertex normal and interpolated (the thesis's per-vertex
// refraction mapping); the reflected ray is formed per pixel from the interpolated normal
// (resolve.frag, over the G-buffer surface.frag writes).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in float albedo;
uniform mat4 view_projection;
uniform vec3 eye;
uniform vec3 forward;
uniform int ortho;       // 1: an orthographic camera (every ray along forward)
uniform float n_path;
out vec3 world;
out vec3 nrm;
out vec3 refr;
void main() {
    world = position;
    nrm = normal;
    vec3 d = ortho == 1 ? forward : normalize(position - eye);
    vec3 n = normalize(normal);
    if (dot(n, d) > 0.0) n = -n;
    refr = refract(d, n, 1.0 / n_path);
    if (dot(refr, refr) == 0.0) refr = reflect(d, n);
    gl_Position = view_projection * vec4(position, 1.0);
}
