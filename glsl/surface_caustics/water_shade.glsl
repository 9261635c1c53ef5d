// The water surface seen from above at one point (§5.1 refraction mapping, §5.2 reflection
// mapping), for the surface mesh's pixels and the flat sea beyond it (resolve.frag):
// the refracted ray t is traced through the sliced object images under the water
// (stacks.glsl), then the floor: over the surface's extent lit by its caustic target (the
// volumes cut at its depth, `floor_caustic`, one texel a floor cell), else beyond it by the
// ambient light only (no sun ray reaches it through the mesh), or deep water; the reflected ray r
// through the vertical slices above the water, else the sky (surface_light.glsl). Composite
// R L_reflected + (1 - R)/n^2 (L_end e^{-c l} + L_w (1 - e^{-c l})) (+ glitter).
uniform vec4 attenuation;
uniform vec4 water_colour;
uniform sampler2D under_img;
uniform sampler2D under_aux;
uniform vec3 under_u;
uniform vec3 under_v;
uniform vec3 under_n;
uniform vec2 under_rect_min;
uniform vec2 under_rect_size;
uniform vec2 under_off;
uniform int under_count;
uniform int under_size;
uniform sampler2D floor_caustic;
uniform vec2 floor_rect_min;
uniform vec2 floor_rect_size;
uniform float floor_depth;
uniform vec4 floor_albedo;
uniform int floor_pattern;
uniform vec4 ambient0;
uniform vec4 k_d;
uniform sampler2D water_shadow;
uniform mat4 water_shadow_matrix;
uniform vec3 water_shadow_dir;
uniform float water_shadow_bias;
// ABOVE_STACK 0: nothing is above the water (no sliced images there): the reflected ray sees
// the sky (src/surface_caustics/shading.rs builds both variants).
#ifndef ABOVE_STACK
#define ABOVE_STACK 1
#endif
#if ABOVE_STACK
uniform sampler2D above_img;
uniform sampler2D above_aux;
uniform vec3 above_u;
uniform vec3 above_v;
uniform vec3 above_n;
uniform vec2 above_rect_min;
uniform vec2 above_rect_size;
uniform vec2 above_off;
uniform int above_count;
uniform int above_size;
#endif

// §5.1 the floor z = -floor_depth at uv in [0, 1)² of its caustic target, whose rectangle is
// the surface's extent: radiance rho/pi (E_h V + E_a(D)) at the centre of the target's texel
// there (a horizontal floor receives E_h itself; V the shadow map along the refracted sun).
// Evaluated where a refracted ray meets the floor, for the cell it meets (what a floor image of
// the target's texels would hold there, without drawing the texels no ray reads).
vec4 floor_radiance(vec2 uv) {
    ivec2 size = textureSize(floor_caustic, 0);
    ivec2 px = min(ivec2(uv * vec2(size)), size - 1);
    vec2 xy = floor_rect_min + (vec2(px) + 0.5) / vec2(size) * floor_rect_size;
    vec3 q = vec3(xy, -floor_depth);
    float v = lit(water_shadow, water_shadow_matrix, water_shadow_dir, water_shadow_bias, q);
    vec4 albedo = floor_albedo * (floor_pattern == 1 ? ripple(xy) : 1.0);
    return albedo / PI * (texelFetch(floor_caustic, px, 0) * v + ambient0 * exp(-k_d * floor_depth));
}

// d: the viewing ray; n: the normal facing the eye; t, r: the refracted and reflected rays.
vec4 shade_water(vec3 world, vec3 d, vec3 n, vec3 t, vec3 r) {
    vec4 R = fresnel4(clamp(-dot(d, n), 0.0, 1.0));

    // Under the water.
    vec4 l_end;
    float dist;
    bool hit = trace_stack(under_img, under_aux, under_u, under_v, under_n, under_rect_min, under_rect_size,
                           under_off, under_count, under_size, true, world, t, l_end, dist);
    if (!hit && floor_depth > 0.0 && t.z < 0.0) {
        float s = (-floor_depth - world.z) / t.z;
        vec3 q = world + s * t;
        vec2 uv = (q.xy - floor_rect_min) / floor_rect_size;
        if (s > 0.0) {
            if (all(greaterThanEqual(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0)))) {
                l_end = floor_radiance(uv);
            } else {
                vec4 albedo = floor_albedo * (floor_pattern == 1 ? ripple(q.xy) : 1.0);
                l_end = albedo / PI * ambient0 * exp(-k_d * floor_depth);
            }
            dist = s;
            hit = true;
        }
    }
    vec4 l_water = water_colour;
    if (hit) {
        vec4 tr = exp(-attenuation * dist);
        l_water = l_end * tr + water_colour * (1.0 - tr);
    }

    // Above the water.
    vec4 l_obj = vec4(0.0);
#if ABOVE_STACK
    bool seen = trace_stack(above_img, above_aux, above_u, above_v, above_n, above_rect_min, above_rect_size,
                            above_off, above_count, above_size, false, world, r, l_obj, dist);
#else
    bool seen = false;
#endif
    vec4 l_refl;
    if (seen) {
        l_refl = R * l_obj + (slope_variance > 0.0 ? glitter(-d, n) : vec4(0.0));
    } else {
        l_refl = surface_reflection(d, n, R);
    }
    return l_refl + (1.0 - R) / (n_water * n_water) * l_water;
}
