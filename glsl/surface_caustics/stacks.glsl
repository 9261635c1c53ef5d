// Looking up the sliced object images (§5.1 refraction mapping, §5.2 reflection mapping),
// src/surface_caustics/slices.rs. A stack is `count` slabs along the unit axis n, slab j
// between offsets off0 + j step and off0 + (j + 1) step; its images are tiles of size x size
// texels stacked vertically in two atlases, `img` (radiance) and `aux` (x: the offset of the
// object point stored there, y: 1 where the slab holds object surface), over the rectangle
// rect_min + rect_size in the (u, v) coordinates of the image plane.
//
// The ray o + s d meets the slabs in order of offset (d.n > 0). For each slab: take the point
// where the ray crosses the slab's mid-plane; if the image is covered there, the object part
// of this slab is what the ray meets — one secant step moves the point to where the ray
// reaches the stored object offset (kept if still covered). The first covered slab wins.
// With `bridge` (the refraction stack), a slab not covered at the crossing also looks at the
// slab above at the same point and takes its surface if that lies in the slab's lower half and
// the ray has passed below it (offset <= this mid-plane's): a surface the ray crosses just
// under a sample plane, at a slant to the images' projection, is otherwise in neither slab
// where the ray crosses their mid-planes (a "crack"; dark dots on fig12b's legs).
// Slabs the ray crosses outside the images' rectangle are skipped without a lookup.
// (u, v) = (x.u, x.v) need not be orthonormal: the refraction stack's is an oblique projection.
bool stack_texel(vec3 p, vec3 u, vec3 v, vec2 rect_min, vec2 rect_size, int size, int j, out ivec2 px) {
    vec2 uv = (vec2(dot(p, u), dot(p, v)) - rect_min) / rect_size;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) return false;
    px = ivec2(floor(uv * float(size))) + ivec2(0, j * size);
    return true;
}

bool trace_stack(sampler2D img, sampler2D aux, vec3 u, vec3 v, vec3 n, vec2 rect_min, vec2 rect_size,
                 vec2 off0_step, int count, int size, bool bridge, vec3 o, vec3 d, out vec4 radiance,
                 out float dist) {
    float dn = dot(d, n);
    if (dn <= 1e-5) return false;
    float on = dot(o, n);
    // Only the slabs where the ray is over the images' rectangle can hold what it meets: the
    // interval of s with (o + s d).(u, v) inside the rectangle, as slab indices (with one slab
    // of margin; an exact skip, not an approximation).
    vec2 ouv = vec2(dot(o, u), dot(o, v));
    vec2 duv = vec2(dot(d, u), dot(d, v));
    vec2 lo = rect_min - ouv;
    vec2 hi = rect_min + rect_size - ouv;
    float s_lo = 0.0;
    float s_hi = 1e30;
    for (int a = 0; a < 2; a++) {
        if (abs(duv[a]) < 1e-8) {
            if (lo[a] > 0.0 || hi[a] < 0.0) return false;
        } else {
            float s1 = lo[a] / duv[a];
            float s2 = hi[a] / duv[a];
            s_lo = max(s_lo, min(s1, s2));
            s_hi = min(s_hi, max(s1, s2));
        }
    }
    if (s_lo > s_hi) return false;
    float j_lo = (on + s_lo * dn - off0_step.x) / off0_step.y;
    float j_hi = (on + min(s_hi, 1e6) * dn - off0_step.x) / off0_step.y;
    if (j_hi < -1.0 || j_lo > float(count) + 1.0) return false;
    int j0 = max(0, int(floor(j_lo)) - 1);
    int j1 = min(count - 1, int(floor(j_hi)) + 1);
    for (int j = j0; j <= j1; j++) {
        float mid = off0_step.x + (float(j) + 0.5) * off0_step.y;
        float s = (mid - on) / dn;
        if (s <= 0.0) continue;
        ivec2 px;
        if (!stack_texel(o + s * d, u, v, rect_min, rect_size, size, j, px)) continue;
        vec4 a = texelFetch(aux, px, 0);
        if (a.y < 0.5) {
            // The crack at the plane above: the slab above holds, at the same point, a surface
            // in its lower half that the ray has already passed below (offset <= this
            // mid-plane's): take it.
            ivec2 pb;
            if (bridge && j > 0 && stack_texel(o + s * d, u, v, rect_min, rect_size, size, j - 1, pb)) {
                vec4 b = texelFetch(aux, pb, 0);
                if (b.y > 0.5 && b.x <= mid && b.x >= mid - off0_step.y) {
                    radiance = texelFetch(img, pb, 0);
                    dist = max((b.x - on) / dn, 0.0);
                    return true;
                }
            }
            continue;
        }
        float s2 = (a.x - on) / dn;
        ivec2 px2;
        if (s2 > 0.0 && stack_texel(o + s2 * d, u, v, rect_min, rect_size, size, j, px2)
            && texelFetch(aux, px2, 0).y > 0.5) {
            px = px2;
            s = s2;
        }
        radiance = texelFetch(img, px, 0);
        dist = s;
        return true;
    }
    return false;
}
