#version 330 core
// §5.1 refraction mapping and §5.2 reflection mapping on the water surface mesh seen from
// above. The vertex shader refracts the viewing ray at every surface grid point P_S (the
// interpolated ray is the refraction mapping's); the reflected ray is formed here from the
// interpolated normal; both are shaded by water_shade.glsl.
in vec3 world;
in vec3 nrm;
in vec3 refr;
uniform vec3 eye;
uniform vec3 forward;
uniform int ortho;
out vec4 radiance;

void main() {
    vec3 d = ortho == 1 ? forward : normalize(world - eye);
    vec3 n = normalize(nrm);
    if (dot(n, d) > 0.0) n = -n;
    vec3 r = reflect(d, n);
    r.z = abs(r.z); // a downward reflection would meet the water again: mirror it
    radiance = shade_water(world, d, n, normalize(refr), r);
}
