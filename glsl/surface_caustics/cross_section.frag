#version 330 core
// §5.1: the triangles S' where the illumination volumes meet a sample plane, accumulated with
// (ONE, ONE) into the slab's tile of the caustic atlas: E_h of four bands (location 0) and the
// flux-weighted ray direction (location 1: sum of w r, sum of w with w = E_h summed over the
// bands), from which the object pass takes the mean direction of the light arriving at each
// texel. Fragments past the tile (a triangle reaching beyond the images' rectangle) are dropped.
// With DIRECTION 0 (the floor's image: a horizontal floor receives E_h itself) only location 0
// is written.
#ifndef DIRECTION
#define DIRECTION 1
#endif
in vec3 world;
in vec3 attr_n;
in vec4 attr_v;
uniform int tile;
layout(location = 0) out vec4 irradiance;
#if DIRECTION
layout(location = 1) out vec4 direction;
#endif
void main() {
    if (outside_tile(tile)) discard;
    irradiance = attr_v;
#if DIRECTION
    float w = attr_v.x + attr_v.y + attr_v.z + attr_v.w;
    direction = vec4(normalize(attr_n) * w, w);
#endif
}
