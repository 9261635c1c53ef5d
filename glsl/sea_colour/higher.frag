#version 330 core
// Corrected method, the orders beyond the second: per map texel, the half-space's radiance of
// orders >= 3 leaving toward the eye (the table of sea_colour/higher.rs, per band, in the
// water) read at the refracted viewing ray's way up -t, added (ONE, ONE) into the integrated
// map. Columns: azimuth atan(y, x) / 2pi (the texture repeats); rows: the angle from the zenith,
// node i at i theta_max / (nodes - 1), clamped at the last.
flat in int tile;
flat in int sub;
uniform sampler2D sample_dir;
uniform sampler2D higher_table;
uniform vec2 higher_grid;   // (theta_max radians, theta nodes)
out vec4 result;
void main() {
    vec4 t = texelFetch(sample_dir, ivec2(gl_FragCoord.xy), 0);
    if (t.w == 0.0) {
        result = vec4(0.0);
        return;
    }
    vec3 up = -normalize(t.xyz);
    float theta = acos(clamp(up.z, -1.0, 1.0));
    // atan(0, 0) is undefined; at the zenith every column holds the same direction.
    float phi = dot(up.xy, up.xy) > 1e-12 ? atan(up.y, up.x) : 0.0;
    float row = min(theta / higher_grid.x, 1.0) * (higher_grid.y - 1.0);
    result = texture(higher_table, vec2(phi / 6.28318530718, (row + 0.5) / higher_grid.y));
}
