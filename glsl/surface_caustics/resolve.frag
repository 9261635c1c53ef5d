#version 330 core
// The view's second half (§5), over the G-buffer that the objects and the surface mesh wrote
// (surface.frag, object_view.frag), in three full-screen passes, each only where the view
// pass left its kind in the stencil (KIND): 2, an object's radiance as drawn; 1, the water
// surface shaded from its point, normal and refracted ray (the reflected ray formed from the
// normal) by water_shade.glsl; 0, where nothing was drawn, the sky with the sun's disc above
// the horizon, and beyond the mesh's border the sea as the flat plane z = 0 (as the CPU
// reference treats it), shaded the same way with the rays of a flat surface. (Not one pass
// branching on the kind: llvmpipe shades all lanes through both sides of a branch, while the
// stencil test skips whole blocks before shading.)
out vec4 radiance;

#if KIND == 2
uniform sampler2D view_radiance;

void main() {
    radiance = texelFetch(view_radiance, ivec2(gl_FragCoord.xy), 0);
}
#else
uniform float n_path;

vec4 water(vec3 world, vec3 d, vec3 n, vec3 t) {
    vec3 r = reflect(d, n);
    r.z = abs(r.z); // a downward reflection would meet the water again: mirror it
    return shade_water(world, d, n, t, r);
}

#if KIND == 1
uniform sampler2D view_point;
uniform sampler2D view_normal;
uniform sampler2D view_refracted;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec3 world = texelFetch(view_point, px, 0).xyz;
    vec3 d = cam_ortho == 1 ? cam_forward : normalize(world - cam_pos);
    radiance = water(world, d, texelFetch(view_normal, px, 0).xyz, texelFetch(view_refracted, px, 0).xyz);
}
#else
void main() {
    vec3 o;
    vec3 d;
    camera_ray(o, d);
    if (d.z >= 0.0 || o.z <= 0.0) {
        radiance = sky_radiance(d, true);
        return;
    }
    vec3 n = vec3(0.0, 0.0, 1.0);
    radiance = water(o + d * (-o.z / d.z), d, n, refract(d, n, 1.0 / n_path));
}
#endif
#endif
