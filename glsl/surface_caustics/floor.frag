#version 330 core
// §5.1 the floor's image (the last layer below the slices): the plane z = -floor_depth over
// the rectangle rect_min + rect_size, texel for texel with its caustic target (the volumes cut
// at the floor's depth). A horizontal floor receives E_h itself. Radiance rho/pi (E_h V +
// E_a(D)) (V: the shadow map along the refracted sun). (The view looks the floor up by its
// plane, so it needs no depth image.)
uniform vec2 rect_min;
uniform vec2 rect_size;
uniform float floor_depth;
uniform vec4 floor_albedo;
uniform int floor_pattern;
uniform sampler2D caustic_e;
uniform vec4 ambient0;
uniform vec4 k_d;
uniform sampler2D water_shadow;
uniform mat4 water_shadow_matrix;
uniform vec3 water_shadow_dir;
uniform float water_shadow_bias;
layout(location = 0) out vec4 radiance;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec2 xy = rect_min + (vec2(px) + 0.5) / vec2(textureSize(caustic_e, 0)) * rect_size;
    vec3 world = vec3(xy, -floor_depth);
    float v = lit(water_shadow, water_shadow_matrix, water_shadow_dir, water_shadow_bias, world);
    vec4 albedo = floor_albedo * (floor_pattern == 1 ? ripple(xy) : 1.0);
    radiance = albedo / PI * (texelFetch(caustic_e, px, 0) * v + ambient0 * exp(-k_d * floor_depth));
}
