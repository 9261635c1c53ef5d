#version 330 core
// The objects seen directly by the camera (their parts above the water; the parts below are
// hidden by the surface in the depth test and seen through it by the refraction mapping):
// rho/pi (E_sun max(0, n.s) V_s + E_refl + E_air), E_refl the reflective caustics (§5.2, the
// §4.2 stencil passes) at this pixel.
in vec3 world;
in vec3 nrm;
in float alb;
uniform vec3 eye;
uniform vec3 sun_dir;
uniform vec4 e_sun;
uniform vec4 e_air;
uniform sampler2D sun_shadow;
uniform mat4 sun_shadow_matrix;
uniform float sun_shadow_bias;
uniform sampler2D reflective;
layout(location = 0) out vec4 radiance;
// The view's G-buffer (resolve.frag): kind 2 = an object, its radiance as written here.
layout(location = 1) out vec4 point;
layout(location = 2) out vec4 normal;
layout(location = 3) out vec4 refracted;
void main() {
    point = vec4(world, 2.0);
    normal = vec4(0.0);
    refracted = vec4(0.0);
    vec3 n = normalize(nrm);
    if (dot(n, world - eye) > 0.0) n = -n; // two-sided: the side the eye sees
    float v = lit(sun_shadow, sun_shadow_matrix, -sun_dir, sun_shadow_bias, world);
    vec4 e_refl = texelFetch(reflective, ivec2(gl_FragCoord.xy), 0);
    radiance = alb / PI * (e_sun * max(0.0, dot(n, sun_dir)) * v + e_refl + e_air);
}
