#version 330 core
// §5.1 sliced object image of slab `tile`: the part of the objects between two sample planes
// (offsets slab.x..slab.y along frame_n = -z, i.e. depths), seen along proj_dir (the refracted
// view; the image plane's (frame_u, frame_v) is oblique, src/surface_caustics/slices.rs).
// Radiance (location 0): rho/pi (E + E_a(z)). The caustic E is taken from the slab's two
// sample planes (tiles `tile` and `tile + 1` of the caustic atlas, drawn with the same (u, v)):
// at each plane E_h at the point m where the refracted sun ray through the object point meets
// it, carried along the ray to the point (x e^{-c dz/|r.z|}), times max(0, -r.n)/|r.z| with r
// the mean direction of the light there; the two interpolated linearly in depth (exact at the
// planes, second order in the spacing between them, where one plane's value for the whole slab
// is first order: a focus near a plane otherwise lights a steep face over the slab's whole
// depth). Times the shadow map along the refracted sun, read at the point moved 2 shadow texels
// along its normal (without it, faces lit at grazing angles shadow themselves). Aux (location 1): (depth of the object point, 1 = covered, 0, 0).
in vec3 world;
in vec3 attr_n;
in vec4 attr_v;
uniform int tile;
uniform vec3 frame_u;
uniform vec3 frame_v;
uniform vec3 proj_dir;
uniform vec2 slab;
uniform float seam;          // metres past the slab's planes still taken as in it (slices.rs SEAM)
uniform vec3 flat_dir;
uniform vec2 rect_min;
uniform vec2 rect_size;
uniform sampler2D caustic_e;
uniform sampler2D caustic_dir;
uniform vec4 attenuation;
uniform vec4 ambient0;
uniform vec4 k_d;
uniform sampler2D water_shadow;
uniform mat4 water_shadow_matrix;
uniform vec3 water_shadow_dir;
uniform float water_shadow_bias;
layout(location = 0) out vec4 radiance;
layout(location = 1) out vec4 aux;
// The caustic irradiance on the object point (normal n) from sample plane `plane` (tile
// `plane` of the caustic atlas) at depth `plane_depth`: E_h where the flat-water refracted sun
// ray through the point meets the plane, carried along the light's mean direction there.
vec4 plane_caustic(int plane, float plane_depth, vec3 n) {
    vec3 m = world + flat_dir * ((-plane_depth - world.z) / flat_dir.z);
    ivec2 size = ivec2(tile_px);
    ivec2 px = ivec2(floor((vec2(dot(m, frame_u), dot(m, frame_v)) - rect_min) / rect_size * vec2(size)));
    vec4 e_h = vec4(0.0);
    vec3 r = flat_dir;
    if (all(greaterThanEqual(px, ivec2(0))) && all(lessThan(px, size))) {
        px.y += plane * tile_px;
        e_h = texelFetch(caustic_e, px, 0);
        vec4 d = texelFetch(caustic_dir, px, 0);
        if (d.w > 0.0) r = normalize(d.xyz / d.w);
    }
    // < 0 from the plane above the point (light lost on the way down), > 0 from the one below.
    float path = (plane_depth + world.z) / abs(r.z);
    return e_h * exp(attenuation * path) * (max(0.0, -dot(r, n)) / abs(r.z));
}
void main() {
    if (outside_tile(tile)) discard;
    float depth = -world.z;
    if (depth < slab.x - seam || depth >= slab.y + seam) discard;
    vec3 n = normalize(attr_n);
    if (dot(n, proj_dir) > 0.0) n = -n; // two-sided: the side seen along the projection
    // water_shadow_bias = 2 texels + 1 mm (ShadowFrame::new): offset by the 2 texels.
    vec3 at = world + n * (water_shadow_bias - 1e-3);
    float v = lit(water_shadow, water_shadow_matrix, water_shadow_dir, water_shadow_bias, at);
    float f = clamp((depth - slab.x) / (slab.y - slab.x), 0.0, 1.0);
    vec4 e = mix(plane_caustic(tile, slab.x, n), plane_caustic(tile + 1, slab.y, n), f) * v;
    vec4 amb = ambient0 * exp(-k_d * depth);
    radiance = attr_v.x / PI * (e + amb);
    aux = vec4(depth, 1.0, 0.0, 0.0);
}
