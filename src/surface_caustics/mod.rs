//! §5 — caustics due to water-surface waves seen from above (Iwasaki, Dobashi & Nishita, "A
//! Fast Rendering Method for Refractive and Reflective Caustics Due to Water Surfaces",
//! Computer Graphics Forum 22(3), 2003): the refractive caustics on the objects under the
//! water in sliced object images, seen through the surface by the refraction mapping (§5.1);
//! the reflective caustics on the objects above it by §4.2's stencil method on *reflected*
//! illumination volumes, and the reflection of those objects by reflection-mapping sliced
//! images of them (§5.2). The light model is [`model`]'s, shared with the CPU reference
//! (`reference::surface_caustics`):
//!
//! - under the water a Lambertian point of albedo ρ and normal n returns
//!   ρ/π (E_⊥ max(0, −r·n) V + E_a0 e^{−K |z|}), its caustic E_⊥ max(0, −r·n) taken from the
//!   illumination volumes' cross-sections S′ at the slab's two sample planes (E_h, flux
//!   conserving), interpolated in depth;
//! - above the water ρ/π (E_sun max(0, n·s) V_s + E_refl + E_air), E_refl the reflective
//!   caustics;
//! - the surface returns R L_reflected + (1 − R)/n² (L_end e^{−c l} + L_w (1 − e^{−c l})),
//!   R = Fresnel(−d·n), L_end what the refracted ray meets l metres on (an object's slice,
//!   the floor), L_w the deep water's radiance.
//!
//! Parameters (`[surface_caustics]`): `planes` slabs under the water of thickness `spacing` Δ
//! (metres; slab k between the sample planes at depths kΔ and (k+1)Δ), `slice_size` texels per
//! side of a sliced image, `floor_size` texels per side of the floor's caustic target (over
//! the surface's extent), `reflection_planes` vertical slabs above the water,
//! `reflected_planes` planes of the reflected volumes at heights (k+1)δ, δ =
//! `reflected_spacing` metres, `shadow_map` texels per side of each shadow map.
//!
//! A frame (`--trace-passes` lists its passes; each pass unit is a file):
//! 1. The surface mesh and the objects (`frame`, `objects`); the `sun shadow map`
//!    (`shadow_maps`), read back: a surface vertex an object hides from the sun lets no
//!    light in or out; the reflective caustics' `G-buffer` (`reflective`), read back.
//! 2. On the CPU: the refracted volumes cut at the sample planes and the floor, the reflected
//!    volumes cut at heights above the water, both culled to what lies near the objects, the
//!    reflected sub-volumes culled against the G-buffer and batched (`water_light::cull`).
//!    Meanwhile the GL draws the water and reflection shadow maps and the first band group's
//!    steps 4 and 5's first pass (which read no volume).
//!
//! Then per group of four bands:
//! 3. The refractive caustics (`cross_sections`, `under_images`): the cross-sections S′
//!    of plane j into tile j of the caustic atlas, the objects of slab k lit by them into tile
//!    k of the sliced images, the cross-sections at the floor's depth into its target (the
//!    floor is exact, not sliced). Meanwhile the CPU builds the group's reflected sub-volume
//!    arrays.
//! 4. The reflection slabs (`above_images`).
//! 5. The reflective caustics (`reflective`): the objects' depth, then per batch figure 7's
//!    back faces and front faces, adding the reflected volume's model at the object point.
//! 6. The view (`view`, `shading`): the objects and the surface mesh into the view's
//!    G-buffer, then each pixel shaded: the refracted and reflected rays looked up in the
//!    stacks, composited with Fresnel, the water's attenuation and colour, and the sky; the
//!    flat sea z = 0 beyond the mesh.
//!
//! The CPU work beside the GL ([`crate::kit::Timer::beside`]) runs in line instead while the
//! context profiles; the image is the same.
//!
//! **Choosing the slice per pixel.** The refracted ray crosses the slabs in depth order; the
//! first slab whose image is covered where the ray crosses its mid-plane holds what the ray
//! meets; one secant step then moves the lookup to where the ray reaches the depth stored in
//! that texel. The images are projected along the camera's mean refracted viewing direction
//! (`slices`; depth still the offset), not straight down as the thesis's: straight down a
//! steep face turned toward the eye is a thin ring in its slab's image, and a ray crossing
//! the mid-plane beside the ring, or crossing a face just under a plane ("cracks" between
//! slabs), falls through to what lies behind; along the view a ray meets in its slab's image
//! the point it meets. A ray crossing a surface just under a sample plane at a slant to the
//! projection is bridged from the slab above (`stacks.glsl`).
mod above_images;
pub mod animate;
mod cross_sections;
mod frame;
mod light;
mod masks;
pub mod model;
mod objects;
mod reflective;
mod section;
mod shading;
mod shadow_maps;
mod slices;
mod splat;
mod under_images;
mod view;

pub use frame::FrameStats;
pub use section::{check_scene, SurfaceCaustics};
