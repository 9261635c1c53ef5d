#version 330 core
// §5.2 the objects above the water as sliced images for their reflection: slab `tile` holds
// the part between offsets slab.x..slab.y along frame_n (the camera's horizontal forward
// direction), above z = 0, seen along frame_n. Radiance rho/pi (E_sun max(0, n.s) V_s + E_air)
// (reflective caustics are not carried into the reflection); aux (offset, 1, 0, 0).
in vec3 world;
in vec3 attr_n;
in vec4 attr_v;
uniform int tile;
uniform vec2 slab;
uniform vec3 frame_n;
uniform vec3 sun_dir;
uniform vec4 e_sun;
uniform vec4 e_air;
uniform sampler2D sun_shadow;
uniform mat4 sun_shadow_matrix;
uniform float sun_shadow_bias;
layout(location = 0) out vec4 radiance;
layout(location = 1) out vec4 aux;
void main() {
    if (outside_tile(tile)) discard;
    float off = dot(world, frame_n);
    if (world.z < 0.0 || off < slab.x || off >= slab.y) discard;
    vec3 n = normalize(attr_n);
    if (dot(n, frame_n) > 0.0) n = -n; // two-sided: the side a reflected ray meets
    float v = lit(sun_shadow, sun_shadow_matrix, -sun_dir, sun_shadow_bias, world);
    radiance = attr_v.x / PI * (e_sun * max(0.0, dot(n, sun_dir)) * v + e_air);
    aux = vec4(off, 1.0, 0.0, 0.0);
}
