#version 330 core
// The G-buffer of the under-water view (src/underwater/objects.rs):
//   mode 0: unit normal facing the eye (xyz) and the distance t along the viewing ray (w);
//   mode 1: albedo per band;
//   mode 2: shadow map: light-space depth s = light_dir . x (metres along the refracted sun).
in vec3 world;
in vec3 nrm;
in float alb;
uniform int mode;
uniform vec4 floor_albedo;
uniform int floor_pattern;
uniform vec3 light_dir;
out vec4 colour;

const float PI = 3.14159265358979;

// Sand ripple marks (BottomPattern::Ripples in src/scene/mod.rs).
float ripple(vec2 p) {
    return 0.85 + 0.15 * sin(2.0 * PI * p.x / 0.7 + 0.8 * sin(2.0 * PI * p.y / 3.1));
}

void main() {
    if (mode == 2) {
        colour = vec4(dot(light_dir, world));
        return;
    }
    vec3 o, d;
    camera_ray(o, d);
    if (mode == 0) {
        vec3 n = normalize(nrm);
        if (dot(n, d) > 0.0) n = -n; // two-sided: the side the eye sees
        colour = vec4(n, dot(world - o, d));
        return;
    }
    colour = alb >= 0.0 ? vec4(alb) : floor_albedo * (floor_pattern == 1 ? ripple(world.xy) : 1.0);
}
