#version 330 core
// §5.1: the triangles S' where the illumination volumes meet a sample plane, accumulated with
// (ONE, ONE) into the slice's caustic target: E_h of four bands (location 0) and the flux-
// weighted ray direction (location 1: sum of w r, sum of w with w = E_h summed over the bands),
// from which the object pass takes the mean direction of the light arriving at each texel.
in vec3 world;
in vec3 attr_n;
in vec4 attr_v;
layout(location = 0) out vec4 irradiance;
layout(location = 1) out vec4 direction;
void main() {
    float w = attr_v.x + attr_v.y + attr_v.z + attr_v.w;
    irradiance = attr_v;
    direction = vec4(normalize(attr_n) * w, w);
}
