// Shadow maps of §5 (src/surface_caustics/model.rs).

// 1 where x is lit along `dir` (orthographic map of light-space depth dot(dir, x)), 0 where an
// occluder nearer the light covers its texel; outside the map lit.
float lit(sampler2D map, mat4 m, vec3 dir, float bias, vec3 x) {
    vec4 c = m * vec4(x, 1.0);
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) return 1.0;
    return dot(dir, x) > texture(map, uv).x + bias ? 0.0 : 1.0;
}
