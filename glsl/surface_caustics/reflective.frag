#version 330 core
// §5.2 reflective caustics, figure 7 step 3 on the reflected illumination volumes: a front
// face in front of the object point P (whose back face lay behind it) adds E_perp (interpolated
// on the face; no attenuation in air) x max(0, -r . n_P) x the visibility of P along the mean
// reflected ray (shadow map of the objects above the water). n_P and P from the G-buffer.
in vec3 world;
in vec3 ray;
in vec4 e;
uniform sampler2D gbuffer;
uniform sampler2D refl_shadow;
uniform mat4 refl_shadow_matrix;
uniform vec3 refl_shadow_dir;
uniform float refl_shadow_bias;
out vec4 colour;
void main() {
    vec4 g = texelFetch(gbuffer, ivec2(gl_FragCoord.xy), 0);
    vec3 o, d;
    camera_ray(o, d);
    vec3 p = o + d * g.w;
    float cos_l = max(0.0, -dot(normalize(ray), g.xyz));
    float vis = lit(refl_shadow, refl_shadow_matrix, refl_shadow_dir, refl_shadow_bias, p);
    colour = g.w > 0.0 ? e * cos_l * vis : vec4(0.0);
}
