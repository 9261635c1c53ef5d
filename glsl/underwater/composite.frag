#version 330 core
// Objects and floor: rho/pi (E_caustic + E_ambient(z)) attenuated toward the eye plus the
// in-scattered ambient light fading to the water colour (src/underwater/composite.rs, src/water_light/mod.rs).
in vec2 uv;
uniform sampler2D gbuffer;
uniform sampler2D albedo_map;
uniform sampler2D irradiance_map;
uniform vec4 attenuation;
uniform vec4 water_colour;
uniform vec4 ambient0;
uniform vec4 k_d;
out vec4 colour;

const float PI = 3.14159265358979;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 g = texelFetch(gbuffer, px, 0);
    if (g.w <= 0.0) discard;
    vec3 o, d;
    camera_ray(o, d);
    vec3 p = o + d * g.w;
    vec4 e = texelFetch(irradiance_map, px, 0) + ambient0 * exp(-k_d * max(-p.z, 0.0));
    vec4 att = exp(-attenuation * g.w);
    colour = texelFetch(albedo_map, px, 0) / PI * e * att + water_colour * (1.0 - att);
}
