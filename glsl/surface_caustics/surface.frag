#version 330 core
// §5.1 refraction mapping and §5.2 reflection mapping on the water surface seen from above.
// The vertex shader refracts and reflects the viewing ray at every surface grid point P_S;
// here the interpolated rays are traced through the sliced object images (stacks.glsl):
// refracted: the underwater slices, then the floor's image, else deep water; reflected: the
// vertical slices of the parts above the water, else the sky (surface_light.glsl). Composite
// R L_reflected + (1 - R)/n^2 (L_end e^{-c l} + L_w (1 - e^{-c l})) (+ glitter).
in vec3 world;
in vec3 nrm;
in vec3 refr;
in vec3 refl;
uniform vec3 eye;
uniform vec3 forward;
uniform int ortho;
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
uniform sampler2D floor_img;
uniform vec2 floor_rect_min;
uniform vec2 floor_rect_size;
uniform float floor_depth;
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
out vec4 radiance;

void main() {
    vec3 d = ortho == 1 ? forward : normalize(world - eye);
    vec3 n = normalize(nrm);
    if (dot(n, d) > 0.0) n = -n;
    vec4 R = fresnel4(clamp(-dot(d, n), 0.0, 1.0));

    // Under the water.
    vec3 t = normalize(refr);
    vec4 l_end;
    float dist;
    bool hit = trace_stack(under_img, under_aux, under_u, under_v, under_n, under_rect_min, under_rect_size,
                           under_off, under_count, under_size, world, t, l_end, dist);
    if (!hit && floor_depth > 0.0 && t.z < 0.0) {
        float s = (-floor_depth - world.z) / t.z;
        vec2 uv = ((world + s * t).xy - floor_rect_min) / floor_rect_size;
        if (s > 0.0 && all(greaterThanEqual(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0)))) {
            l_end = texture(floor_img, uv);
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
    vec3 r = normalize(refl);
    vec4 l_obj;
    bool seen = trace_stack(above_img, above_aux, above_u, above_v, above_n, above_rect_min, above_rect_size,
                            above_off, above_count, above_size, world, r, l_obj, dist);
    vec4 l_refl;
    if (seen) {
        l_refl = R * l_obj + (slope_variance > 0.0 ? glitter(-d, n) : vec4(0.0));
    } else {
        l_refl = surface_reflection(d, n, R);
    }
    radiance = l_refl + (1.0 - R) / (n_water * n_water) * l_water;
}
