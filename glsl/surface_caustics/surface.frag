#version 330 core
// §5.1 refraction mapping and §5.2 reflection mapping on the water surface mesh seen from
// above, first half: the vertex shader refracts the viewing ray at every surface grid point
// P_S (the interpolated ray is the refraction mapping's); here the point, the normal facing
// the eye and the refracted ray are written to the view's G-buffer (attachments 1-3,
// kind 1 = surface), and resolve.frag shades them once a pixel (water_shade.glsl): shading
// here would run the lookups for every fragment of the surface's small triangles, which
// llvmpipe shades in whole 4 x 4 blocks.
in vec3 world;
in vec3 nrm;
in vec3 refr;
uniform vec3 eye;
uniform vec3 forward;
uniform int ortho;
layout(location = 0) out vec4 radiance;
layout(location = 1) out vec4 point;
layout(location = 2) out vec4 normal;
layout(location = 3) out vec4 refracted;

void main() {
    vec3 d = ortho == 1 ? forward : normalize(world - eye);
    vec3 n = normalize(nrm);
    if (dot(n, d) > 0.0) n = -n;
    radiance = vec4(0.0);
    point = vec4(world, 1.0);
    normal = vec4(n, 0.0);
    refracted = vec4(normalize(refr), 0.0);
}
