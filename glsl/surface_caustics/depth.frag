#version 330 core
// Shadow maps: light-space depth dot(light_dir, x). With CLIP 1, clip = 1 keeps only the parts
// under the mean surface (the map along the refracted sun, whose rays exist only in the
// water) and clip = 2 only those above it; with CLIP 0 (the sun's map, the reflective
// caustics' Z-buffer) nothing is clipped, and without a discard in the shader the rasteriser
// can test depth before shading.
#ifndef CLIP
#define CLIP 1
#endif
in vec3 world;
in vec3 nrm;
in float alb;
uniform vec3 light_dir;
#if CLIP
uniform int clip; // 1: only under z = 0, 2: only above it
#endif
out vec4 colour;
void main() {
#if CLIP
    if ((clip == 1 && world.z > 0.0) || (clip == 2 && world.z < 0.0)) discard;
#endif
    colour = vec4(dot(light_dir, world));
}
