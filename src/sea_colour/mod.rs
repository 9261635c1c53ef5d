//! §3 — the colour of the sea with single and second-order scattering by scattering maps
//! (Iwasaki, Dobashi & Nishita, "A Volume Rendering Approach for Sea Surfaces Taking into
//! Account Second Order Scattering Using Scattering Maps", Volume Graphics 2003; thesis §3.1).
//!
//! Per band, the radiance reaching the eye from the sea is the sun and the sky reflected at the
//! wavy surface (Fresnel R), plus, refracted out with T = 1 − R and the n² radiance change
//! (L/n² is invariant along a refracted ray), the light scattered once and twice in the water
//! along the refracted viewing ray and the light reflected by the floor:
//!
//!   L = R (L_sky + L_sun) + T/n² [ ∫ G(z) (J1 + J2)(z) ds + L_floor ]
//!
//! The view-ray integral is sampled on K sample planes at depths z_k = (k + ½) Δz, and at the
//! sample point P_k the second order is Eq. (1):
//!
//!   L2(z_k) ≈ G(z_k) Σ_{m=1}^{n_d} β(α′(ω_m)) L1(z_k, ω_m) ΔΩ_m,   G(z_k) = e^{−c z_k sec θ_ji}
//!
//! β the volume scattering function (m⁻¹ sr⁻¹), α′ the angle between ω_m and the way to the
//! eye, L1 the single-scattered radiance arriving from direction m (W m⁻² sr⁻¹ nm⁻¹), ΔΩ_m
//! its solid angle (sr: the sin θ Δθ Δφ weight, derived in `directions.rs`), c the beam
//! attenuation (m⁻¹), θ_ji the refracted ray's angle from the vertical. The scene model (beams
//! in the water, bathymetry, closed forms, shared with the CPU reference) is [`model`]; the
//! precomputed tables are `tables.rs`.
//!
//! **Parameters** (`[sea_colour]`, [`crate::scene::SeaColourParams`]): `planes` K; `spacing` Δz
//! (metres; at most 0.1/c_min); `n_theta` × `n_phi` = n_d directions; `sky_theta` × `sky_phi` sky
//! beams; `table_grid` (the distance table's points per side); `table_lengths` (the luminance
//! table's path lengths); `map_stride` (map texels every that many surface grid vertices).
//!
//! **The two methods** ([`crate::scene::Method`], the scene's `method`):
//! - `thesis` (the default): Eq. (1) as published — the paper's (θ, φ) grid about the vertical,
//!   β(α′) and L1 taken at the n_d cell centres, weighted sin θ_m Δθ Δφ (`directions.rs` says
//!   why sin θ and not the summary's sin α′), summed (ONE, ONE) and multiplied by the
//!   attenuation map; the integrated map read bilinearly between its vertices.
//! - `corrected`: the same passes, Eq. (1) integrated better — the grid about the sun's refracted
//!   beam with rings that split the phase function's distribution; L1 and β integrated over each
//!   cell, the sun's light and β toward the eye as one product over the cell (the two forward
//!   peaks lie in different cells); the peak of β about the way to the eye analytically; the map
//!   read by Catmull-Rom (no seams). Its second order is within 1.2% of the reference for every
//!   phase function of the scene format (`tests/sea_colour_second_order.rs`).
//!
//! **The passes** (per group of four bands; one file each, shaders in `glsl/sea_colour/`):
//! 1. `samples.rs` — the sample points (CPU): every map texel's refracted viewing ray.
//! 2. `single.rs` — the single-scattering maps J1 of every plane.
//! 3. `second.rs` — Eq. (1): luminance map × VSF map per direction, accumulated (ONE, ONE);
//!    in the corrected method `peak.rs` adds the forward peak of β around the way to the eye
//!    and the sun's light from its table.
//! 4. `attenuation.rs` — the attenuation maps G(z_k) over each plane's slab, and both
//!    scattering atlases multiplied by them by blending (DST_COLOR, ZERO).
//! 5. `integrate.rs` — the planes' maps summed into one map on the surface grid (corrected
//!    method, `--scattering all`: `higher.rs` adds the orders beyond the second); `image.rs` —
//!    the surface mesh: reflection, the integrated scattering (read between the vertices as
//!    [`MapReading`] says), the floor.
//!
//! `pipeline.rs` runs them ([`SeaColour`]); `data.rs` builds the scene's tables, `kept.rs`
//! keeps what a new scene leaves unchanged; `dump.rs` writes the maps (`--dump-maps`).
mod attenuation;
mod data;
mod directions;
mod dump;
mod floor;
mod higher;
mod image;
mod integrate;
mod kept;
mod maps;
pub mod model;
mod peak;
mod pipeline;
mod samples;
mod second;
mod single;
mod tables;

pub use crate::kit::Scattering;
pub use higher::OrdersTally;
pub use image::MapReading;
pub use pipeline::{check_scene, SeaColour};
