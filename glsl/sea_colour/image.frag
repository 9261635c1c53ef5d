#version 330 core
// §3 image: the light reaching the eye from the sea, per band:
//   L = R (sky + sun glitter)                                          reflected at the surface
//     + T / n^2 [ S(uv) + L_floor exp(-c s_floor) ]
// S: the scattering maps of all sample planes integrated along the view ray (integrate.frag),
// sampled at this fragment's position on the surface grid; the floor is hit by this pixel's
// own refracted ray.
in vec3 world_pos;
in vec3 world_normal;
in vec2 grid_uv;
uniform int from_mesh;
uniform float n_path;
uniform vec4 attenuation;
uniform sampler2D scattering;    // integrated scattering map on the surface grid
uniform ivec2 grid;
uniform vec4 grid_extent;        // mesh min x, min y, max x, max y
uniform sampler2D beams;
uniform int beam_count;
uniform vec4 floor_albedo;       // per band; 0: no floor
uniform int floor_pattern;
out vec4 result;

// S at grid coordinates uv (clamped to the grid), by hand with texelFetch: an RGBA32F texture
// is filterable only with OES_texture_float_linear on OpenGL ES 3.0. CATMULL_ROM_READ 0:
// bilinear between the four vertices around uv (the thesis's), continuous, its slope jumping on
// every grid line (seams on a smooth sea). 1: Catmull-Rom over the 4 x 4 around it, through the
// vertices' values with a continuous slope, its overshoot beside a steep change (a floor rising
// through the planes) cut at 0. A #define, not a uniform: on llvmpipe a uniform branch between
// the two slowed the bilinear read.
#if CATMULL_ROM_READ
// Catmull-Rom weights of the four vertices around a point at fraction x past the second.
vec4 catmull_rom(float x) {
    float x2 = x * x;
    float x3 = x2 * x;
    return vec4(-0.5 * x3 + x2 - 0.5 * x, 1.5 * x3 - 2.5 * x2 + 1.0, -1.5 * x3 + 2.0 * x2 + 0.5 * x, 0.5 * x3 - 0.5 * x2);
}

vec4 scattering_at(vec2 uv) {
    vec2 f = clamp(uv, vec2(0.0), vec2(grid - 1));
    ivec2 i0 = ivec2(min(floor(f), vec2(max(grid - 2, ivec2(0)))));
    vec2 w = f - vec2(i0);
    vec4 wx = catmull_rom(w.x);
    vec4 wy = catmull_rom(w.y);
    vec4 s = vec4(0.0);
    for (int y = 0; y < 4; ++y) {
        int j = clamp(i0.y - 1 + y, 0, grid.y - 1);
        vec4 row = vec4(0.0);
        for (int x = 0; x < 4; ++x) {
            row += wx[x] * texelFetch(scattering, ivec2(clamp(i0.x - 1 + x, 0, grid.x - 1), j), 0);
        }
        s += wy[y] * row;
    }
    return max(s, vec4(0.0));
}
#else
vec4 scattering_at(vec2 uv) {
    vec2 f = clamp(uv, vec2(0.0), vec2(grid - 1));
    ivec2 i0 = ivec2(min(floor(f), vec2(max(grid - 2, ivec2(0)))));
    ivec2 i1 = min(i0 + 1, grid - 1);
    vec2 w = f - vec2(i0);
    return mix(mix(texelFetch(scattering, i0, 0), texelFetch(scattering, ivec2(i1.x, i0.y), 0), w.x),
               mix(texelFetch(scattering, ivec2(i0.x, i1.y), 0), texelFetch(scattering, i1, 0), w.x), w.y);
}
#endif

void main() {
    vec3 origin;
    vec3 dir;
    camera_ray(origin, dir);
    vec3 p;
    vec3 n;
    vec2 uv;
    if (from_mesh == 1) {
        p = world_pos;
        n = normalize(world_normal);
        uv = grid_uv;
    } else {
        if (dir.z >= 0.0 || origin.z <= 0.0) { result = sky_radiance(dir, true); return; }
        p = origin + dir * (-origin.z / dir.z);
        n = vec3(0.0, 0.0, 1.0);
        // Beyond the grid the maps are not defined: use the nearest grid vertex's (clamped).
        uv = (p.xy - grid_extent.xy) / (grid_extent.zw - grid_extent.xy) * vec2(grid - 1);
    }
    if (dot(dir, n) > 0.0) n = -n;
    vec4 R = fresnel4(-dot(dir, n));
    vec4 l = surface_reflection(dir, n, R);
    vec3 t = refract(dir, n, 1.0 / n_path);
    if (t.z < 0.0) {
        vec4 water = scattering_at(uv);
        float sf = floor_hit(p, t);
        if (sf < 1e29) {
            vec3 q = p + t * sf;
            vec3 nb = floor_normal(q.xy);
            float depth = max(0.0, -q.z);
            vec4 e = vec4(0.0);
            for (int j = 0; j < beam_count; ++j) {
                vec4 b = texelFetch(beams, ivec2(j, 0), 0);
                e += texelFetch(beams, ivec2(j, 1), 0) * exp(-attenuation * depth / b.w) * max(0.0, -dot(b.xyz, nb));
            }
            float pattern = floor_pattern == 1 ? ripple(q.xy) : 1.0;
            water += floor_albedo * pattern / PI * e * exp(-attenuation * sf);
        }
        l += (1.0 - R) / (n_water * n_water) * water;
    }
    result = l;
}
