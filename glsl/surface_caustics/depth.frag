#version 330 core
// Shadow maps: light-space depth dot(light_dir, x). clip = 1 keeps only the parts under
// the mean surface (the map along the refracted sun, whose rays exist only in the water).
in vec3 world;
in vec3 nrm;
in float alb;
uniform vec3 light_dir;
uniform int clip; // 0: everything, 1: only under z = 0, 2: only above it
out vec4 colour;
void main() {
    if ((clip == 1 && world.z > 0.0) || (clip == 2 && world.z < 0.0)) discard;
    colour = vec4(dot(light_dir, world));
}
