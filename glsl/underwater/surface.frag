#version 330 core
// The surface seen from below: Snell's window (sky radiance x T x n^2 plus R x water colour)
// and total internal reflection outside it (the water colour), attenuated toward the eye with
// in-scattered ambient light. Mirrors BandOptics::from_below (src/water_light/mod.rs).
in vec3 world;
in vec3 nrm;
uniform float n_path;          // band-mean index: the refracted direction
uniform vec4 attenuation;      // c per band, m^-1
uniform vec4 water_colour;     // L_w per band
out vec4 colour;

void main() {
    vec3 o, d;
    camera_ray(o, d);
    float t = dot(world - o, d);
    vec3 n = normalize(nrm);
    vec3 nf = dot(d, n) > 0.0 ? -n : n;
    float cos_w = abs(dot(d, n));
    vec3 tr = refract(d, nf, n_path);
    vec4 l = water_colour;
    if (tr != vec3(0.0) && tr.z > 0.0) {
        vec4 sky_l = sky_radiance(normalize(tr), true);
        for (int k = 0; k < 4; k++) {
            float r = fresnel(cos_w, n_water[k], 1.0);
            l[k] = r >= 1.0 ? water_colour[k]
                            : (1.0 - r) * n_water[k] * n_water[k] * sky_l[k] + r * water_colour[k];
        }
    }
    vec4 att = exp(-attenuation * t);
    colour = l * att + water_colour * (1.0 - att);
}
