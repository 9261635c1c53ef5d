#version 330 core
// Camera G-buffer of the objects for the reflective-caustic stencil passes: the unit normal
// facing the eye (xyz) and the distance t along the viewing ray (w).
in vec3 world;
in vec3 nrm;
in float alb;
out vec4 colour;
void main() {
    vec3 o, d;
    camera_ray(o, d);
    vec3 n = normalize(nrm);
    if (dot(n, d) > 0.0) n = -n;
    colour = vec4(n, dot(world - o, d));
}
