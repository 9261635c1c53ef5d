#version 330 core
// Sub-volume faces for the stencil caustics of §4.2 (figure 7), §4 and §5.2 alike (refracted
// and reflected volumes): the convex hull of each sub-volume's six corners
// (src/water_light/hull.rs). Per corner: its position, ray and interpolated E_perp (world, ray,
// e: the face's own values, the thesis's form). caustic.frag evaluates the volume model at the
// object point P instead, from its volume's terms that every corner of a sub-volume carries
// alike and that pass on flat (src/water_light/caustics.rs, SlabTerms): per corner v of the
// volume's triangle the surface point o_v of its ray, the unit ray r_v and the flux term
// K_v = Phi T_v / |r_v.z| (4 bands; R instead of T for reflected volumes), the focusing
// clamp's floor A_min and the z of the slab's bounding planes.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 direction;  // the vertex's refracted ray (unit)
layout(location = 2) in vec4 e_perp;     // beam irradiance perpendicular to the ray, 4 bands
layout(location = 3) in vec3 origin0;
layout(location = 4) in vec3 origin1;
layout(location = 5) in vec3 origin2;
layout(location = 6) in vec3 ray0;
layout(location = 7) in vec3 ray1;
layout(location = 8) in vec3 ray2;
layout(location = 9) in vec4 flux0;
layout(location = 10) in vec4 flux1;
layout(location = 11) in vec4 flux2;
layout(location = 12) in float area_min;
layout(location = 13) in vec2 levels;  // z of the slab's top and bottom planes
uniform mat4 view_projection;
out vec3 world;
out vec3 ray;
out vec4 e;
flat out vec3 vol_origin[3];
flat out vec3 vol_ray[3];
flat out vec4 vol_flux[3];
flat out float vol_area_min;
flat out vec2 vol_levels;
void main() {
    world = position;
    ray = direction;
    e = e_perp;
    vol_origin[0] = origin0;
    vol_origin[1] = origin1;
    vol_origin[2] = origin2;
    vol_ray[0] = ray0;
    vol_ray[1] = ray1;
    vol_ray[2] = ray2;
    vol_flux[0] = flux0;
    vol_flux[1] = flux1;
    vol_flux[2] = flux2;
    vol_area_min = area_min;
    vol_levels = levels;
    gl_Position = view_projection * vec4(position, 1.0);
}
