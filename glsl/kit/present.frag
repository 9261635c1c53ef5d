#version 330 core
// Adds one band group's radiance (four wavelengths, one per channel) to the host's target in
// linear sRGB: rgb += M · L, with M the group's 3 × 4 block of the spectral → linear sRGB map
// (rows 0–2 of `to_linear_srgb`; the padding channels' columns are 0), and alpha += `alpha`.
uniform sampler2D group_radiance;
uniform mat4 to_linear_srgb;
// The lower-left corner of the drawn rectangle in the host's target, pixels.
uniform ivec2 origin;
uniform float alpha;
out vec4 colour;
void main() {
    vec4 radiance = texelFetch(group_radiance, ivec2(gl_FragCoord.xy) - origin, 0);
    colour = vec4((to_linear_srgb * radiance).rgb, alpha);
}
