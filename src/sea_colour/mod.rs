//! §3 — the colour of the sea with second-order scattering by scattering maps (Iwasaki,
//! Dobashi & Nishita, "A Volume Rendering Approach for Sea Surfaces Taking into Account Second
//! Order Scattering Using Scattering Maps", Volume Graphics 2003; thesis §3.1, Eq. (1)).
//!
//! The light reaching the eye from the sea, per band: the sun and sky reflected at the wavy
//! surface (Fresnel; as the foundation scene), plus, refracted out of the water with its
//! Fresnel transmittance T and the n² radiance change (L_air = T L_water / n²; L/n² is invariant
//! along a refracted ray), the light scattered once and twice in the water along the refracted
//! viewing ray, and the light reflected by the floor. The scene model (beams in the water,
//! bathymetry, closed forms) is [`model`]; the direction grid and the sin θ weight of Eq. (1)
//! are derived in [`directions`]; the precomputed tables are [`tables`].
//!
//! **The method, as passes** (per group of four bands; `glsl/sea_colour/`):
//! 1. *Sample points* (CPU, per frame): at every surface grid vertex the viewing ray is refracted
//!    with the vertex normal; the vertex, its refracted direction and its distance to the floor
//!    are uploaded as textures (the sample point on plane k is V + t (V.z + z_k)/(−t.z)). Every
//!    map below is a texture on this grid, one tile per sample plane in an atlas.
//! 2. *Single scattering maps* (`single.frag`, one instance per plane):
//!    J1 = Σ_j β(ω_j·(−t)) E_j e^{−c z_k/μ_j}.
//! 3. *Scattering maps, Eq. (1)* (`second.frag`, K × n_d instances, additive blending into an
//!    RGBA32F accumulation target): for each direction m the luminance map L1(z_k, ω_m) ΔΩ_m —
//!    looked up in the precomputed luminance table by the path length back to the surface or,
//!    for light coming up, to the floor, |P_k Q_P|, from the precomputed distance table — times
//!    the VSF map β(α′(ω_m)).
//! 4. *Attenuation maps* (`attenuation.frag`): G(z_k) = e^{−c s_k} integrated over the slab of the
//!    view ray plane k stands for (so the maps' sum is the view-ray integral), 0 below the floor;
//!    both scattering atlases are then multiplied by it with blending (DST_COLOR, ZERO).
//! 5. *Image* (`image.frag`): the surface mesh, reflection per pixel, and the scattering maps
//!    of all planes summed at the pixel's grid position, plus the floor hit by the pixel's own
//!    refracted ray, attenuated.
pub mod directions;
mod frame;
pub mod model;
mod pipeline;
mod present;
mod scattering;
pub mod tables;

pub use pipeline::{check_scene, Scattering, SeaColour};
