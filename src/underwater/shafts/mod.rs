//! §4.1 light shafts: the tetrahedra of every sub-volume with the radiance scattered toward the
//! eye at their vertices (Iwasaki et al., Pacific Graphics 2001; CGF 21(4) 2002), and their
//! pass ([`ShaftPasses`]).
//!
//! At a sub-volume vertex x with refracted ray direction r and beam irradiance E_⊥ (flux
//! conserving, `illumination`), the radiance scattered toward the eye and reaching it is
//!     L_x = β(α) E_⊥ e^{−c l} V(x),   cos α = r · ω_eye,
//! (β the volume scattering function, m⁻¹ sr⁻¹; l = |x − eye|, metres; ω_eye the unit direction
//! from x to the eye; V the shadow-map visibility of the vertex, 0 or 1), the thesis's
//! L_{P_i} exp(−c l_i). Inside a tetrahedron the interpolated quantity Q is linear,
//! Q(x) = Q₀ + g·(x − x₀), with the gradient g solved from the four vertex values (per band).
//! Which Q (`underwater.phase_at`, [`PhaseAt`]):
//!
//! - **`"fragment"` (default).** Q = E_⊥ e^{−c l} V at the vertices, and β per fragment: along
//!   one viewing ray ω_eye = −d is fixed and in the tetrahedron the beam direction is taken as
//!   its volume's mean direction r̄ (a flat attribute), so β(α) with cos α = −r̄·d is constant
//!   along the chord and ∫ β Q dt = β ∫ Q dt exactly. β comes from a table over α
//!   (`phase_table`).
//! - **`"vertex"` (the thesis, §4.1 as published).** Q = L_x, β included at the vertices. A
//!   strongly forward-peaked β is then interpolated linearly between vertices that see the sun
//!   at different angles, and a tetrahedron holding a vertex near the eye's own refracted sun
//!   direction spreads that vertex's peak over its whole projection: the shafts come out too
//!   bright unless the cells and sample planes are refined.
//!
//! **Thickness d_i (GL 3.3 only).** The sum Σ L_i exp(−c l_i) d_i over the tetrahedra along a
//! pixel's ray is computed exactly for the linear interpolant: along the ray x = o + t d the
//! interpolant is Q(t) = Q_f + (g·d)(t − t_f), whose antiderivative
//!     F(t) = Q(t)(t − t₀) − (g·d)(t − t₀)²/2
//! (any t₀ common to the tetrahedron's faces on the ray) the fragment shader evaluates on each
//! face fragment from the interpolated Q (perspective-correct interpolation is exactly the
//! 3D-linear one on a face), times β for `"fragment"`. Back faces add +F(t_back), front faces
//! −F(t_front) (additive blending, no depth test, no culling), so each tetrahedron contributes
//! ∫ L dt over its chord with no per-pixel sorting. Faces beyond the scene's distance t_s
//! (G-buffer) are clamped to it, F(t_s) with Q(t_s) = Q + (g·d)(t_s − t): objects and the
//! floor end the shafts. A tetrahedron containing the eye has its front faces clipped; F(0) =
//! 0, so its back faces alone give ∫₀^{t_back}. Errors: (1) the linear interpolation of Q
//! between vertices (the thesis's discretisation: e^{−c l} and the shadow's edge are
//! nonlinear, with `"vertex"` β(α) too; E_⊥ ∝ 1/A(d) interpolated linearly between two planes
//! overshoots the volume's flux wherever the cross-section's area changes, which
//! [`flux_conserving_factor`] corrects per sub-volume), (2) shadows resolved per vertex only
//! (a shadow edge is blurred over one sub-volume), (3) float cancellation in F(t_b) − F(t_f),
//! kept small by the reference distance t₀ (`arrays::reference_distance`), (4) for a
//! tetrahedron crossing the near plane with the eye outside it, the piece between the eye and
//! the near plane (≤ `near`) is counted from 0, (5) with `"fragment"`, β at the volume's mean
//! beam direction rather than the local interpolated one.
//!
//! **Work (exact savings only).** The pass is bound by its fragments, several per tetrahedron
//! a ray crosses. [`tetra_geometry`] leaves out the tetrahedra of sub-volumes that
//! `water_light::cull` finds wholly off screen and tetrahedra wholly outside one clip plane
//! (no fragment either way: the image is unchanged bit for bit). A face two drawn tetrahedra
//! share is drawn once: within a sub-volume (its two diagonal cuts) and between the
//! sub-volumes of neighbouring volumes in one slab (their side quads, which carry both
//! tetrahedra's attributes: `shafts_pair.frag`). Where a slab holds a focus the prism twists
//! and its tetrahedra overlap, and past a focus neighbouring volumes overlap: a "shared" face
//! then has both tetrahedra on one side and stays two faces
//! (`face_sums_equal_the_chord_integrals` has such slabs). ∇Q · d comes from the interpolated
//! ∇Q · (x − eye) (`arrays::Slope`): 4 floats a vertex instead of a flat 12. The vertices' Q is
//! only evaluated where a drawn tetrahedron uses them.
use glam::Vec3;

use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::scene::camera::CameraFrame;
use crate::scene::PhaseAt;
use crate::water_light::BandOptics;

/// The interpolated quantity Q at every sub-volume vertex (module docs): E_⊥ e^{−c l} V for
/// [`PhaseAt::Fragment`], β(α) E_⊥ e^{−c l} V for [`PhaseAt::Vertex`]; 4 bands of `group`
/// per vertex (vertex-major, zero past the last band). Vertices with `needed(v)` false (no
/// drawn tetrahedron uses them, `water_light::cull`) get 0 without being evaluated.
pub(super) fn vertex_radiance(
    verts: &SlabVertices,
    bands: &[BandOptics],
    group: usize,
    eye: &CameraFrame,
    phase_at: PhaseAt,
    visible: impl Fn(Vec3) -> f32 + Sync,
    needed: impl Fn(usize) -> bool + Sync,
) -> Vec<[f32; 4]> {
    let parts = crate::parallel::map_ranges(verts.count, 4096, |range| {
        range
            .map(|v| {
                if !needed(v) {
                    return [0.0; 4];
                }
                let x = Vec3::from_slice(&verts.positions[3 * v..3 * v + 3]);
                let r = Vec3::from_slice(&verts.directions[3 * v..3 * v + 3]);
                let (to_eye, l) = if eye.orthographic {
                    (-eye.forward, (x - eye.position).dot(eye.forward).max(0.0))
                } else {
                    let d = eye.position - x;
                    (d.normalize_or(Vec3::Z), d.length())
                };
                let vis = visible(x);
                let mut out = [0.0; 4];
                if vis > 0.0 {
                    let cos_a = r.dot(to_eye).clamp(-1.0, 1.0);
                    for (k, o) in out.iter_mut().enumerate() {
                        let b = group * 4 + k;
                        if b < bands.len() {
                            let e = verts.e_perp[(v * verts.band_groups + group) * 4 + k];
                            let beta = match phase_at {
                                PhaseAt::Vertex => bands[b].iop.vsf(cos_a),
                                PhaseAt::Fragment => 1.0,
                            };
                            *o = beta * e * (-bands[b].c * l).exp() * vis;
                        }
                    }
                }
                out
            })
            .collect::<Vec<_>>()
    });
    parts.concat()
}

mod arrays;
mod geometry;
mod pass;
pub(super) use geometry::{tetra_geometry, TetraGeometry};
pub(super) use pass::{ShaftPasses, ShaftsUniforms};

/// The flux-conserving factor of slab `s` of volume `t` for the shafts' linear interpolant.
///
/// In the volume model the beam irradiance is E = W / max(|A|, A_min) (W = Φ T e^{−c l} / |r.z|,
/// smooth; A the cross-section's horizontal area, exactly quadratic in the slab parameter
/// u ∈ [0, 1] since the corners move linearly), so the slab holds ∫₀¹ |A| E du = W ∫ |A| /
/// max(|A|, A_min) du (= W unclamped) of "flux × thickness". The tetrahedra interpolate E
/// linearly between the levels instead, which holds W ∫₀¹ |A(u)| ((1 − u)/A₀ + u/A₁) du: more
/// than W wherever the area changes between the planes (A(u) (1/A₀ + 1/A₁)/2 ≥ 1 for A linear,
/// by the AM–HM inequality: focusing and defocusing alike, ×2.5 at the middle of a slab with
/// A₁/A₀ = 0.1). The factor is the ratio of the two, so that every slab carries its volume's
/// flux exactly (1 under a flat surface); the light's distribution inside the slab stays the
/// linear interpolant's.
fn flux_conserving_factor(vols: &IlluminationVolumes, t: usize, s: usize) -> f32 {
    use crate::illumination::{clamp_area, signed_area_xy};
    let tri = vols.volume_triangle(t).map(|v| v as usize);
    let top = vols.signed_area(t, 0);
    let signed = |u: f32| {
        let p = tri.map(|v| vols.level_position(v, s).lerp(vols.level_position(v, s + 1), u));
        signed_area_xy(p[0], p[1], p[2])
    };
    // The signed area is the quadratic through its values at u = 0, ½, 1.
    let (s0, sh, s1) = (signed(0.0), signed(0.5), signed(1.0));
    let (c1, c2) = (4.0 * sh - 3.0 * s0 - s1, 2.0 * (s0 + s1) - 4.0 * sh);
    let area = |u: f32| (s0 + u * (c1 + u * c2)).abs();
    let m = clamp_area(0.0, top); // the clamp's floor
    let (a0, a1) = (vols.effective_area(t, s), vols.effective_area(t, s + 1));
    // Midpoint rule on 64 sub-intervals: both integrands are smooth but for |A|'s kink at a focus.
    const N: usize = 64;
    let (mut exact, mut linear) = (0.0f64, 0.0f64);
    for k in 0..N {
        let u = (k as f32 + 0.5) / N as f32;
        let a = area(u);
        exact += (a / a.max(m)) as f64;
        linear += (a * ((1.0 - u) / a0 + u / a1)) as f64;
    }
    let f = (exact / linear) as f32;
    if f.is_finite() && f > 0.0 {
        f
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests;
