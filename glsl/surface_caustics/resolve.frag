#version 330 core
// The view's second half (§5), once a pixel over the G-buffer that the objects and the
// surface mesh wrote (surface.frag, object_view.frag; kind in point.w): an object's radiance
// as drawn; the water surface shaded from its point, normal and refracted ray (the reflected
// ray formed from the normal) by water_shade.glsl; where nothing was drawn, the sky with the
// sun's disc above the horizon, and beyond the mesh's border the sea as the flat plane z = 0
// (as the CPU reference treats it), shaded the same way with the rays of a flat surface.
uniform float n_path;
uniform sampler2D view_radiance;
uniform sampler2D view_point;
uniform sampler2D view_normal;
uniform sampler2D view_refracted;
out vec4 radiance;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 p = texelFetch(view_point, px, 0);
    if (p.w > 1.5) { // an object
        radiance = texelFetch(view_radiance, px, 0);
        return;
    }
    vec3 world;
    vec3 d;
    vec3 n;
    vec3 t;
    if (p.w > 0.5) { // the surface mesh
        world = p.xyz;
        d = cam_ortho == 1 ? cam_forward : normalize(world - cam_pos);
        n = texelFetch(view_normal, px, 0).xyz;
        t = texelFetch(view_refracted, px, 0).xyz;
    } else {
        vec3 o;
        camera_ray(o, d);
        if (d.z >= 0.0 || o.z <= 0.0) {
            radiance = sky_radiance(d, true);
            return;
        }
        world = o + d * (-o.z / d.z);
        n = vec3(0.0, 0.0, 1.0);
        t = refract(d, n, 1.0 / n_path);
    }
    vec3 r = reflect(d, n);
    r.z = abs(r.z); // a downward reflection would meet the water again: mirror it
    radiance = shade_water(world, d, n, t, r);
}
