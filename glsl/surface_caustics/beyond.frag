#version 330 core
// The background behind the surface mesh (§5): the sky with the sun's disc above the horizon,
// and beyond the mesh's border the sea as the flat plane z = 0 (as the CPU reference treats
// it), shaded like the mesh (water_shade.glsl) with the refracted and reflected rays of a flat
// surface. Drawn first; the mesh and the objects overwrite it.
uniform float n_path;
out vec4 radiance;

void main() {
    vec3 o;
    vec3 d;
    camera_ray(o, d);
    if (d.z >= 0.0 || o.z <= 0.0) {
        radiance = sky_radiance(d, true);
        return;
    }
    vec3 world = o + d * (-o.z / d.z);
    vec3 n = vec3(0.0, 0.0, 1.0);
    vec3 r = reflect(d, n);
    radiance = shade_water(world, d, n, refract(d, n, 1.0 / n_path), r);
}
