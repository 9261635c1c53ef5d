//! §4.1 light shafts: the tetrahedra of every sub-volume with the radiance scattered toward the
//! eye at their vertices (Iwasaki et al., Pacific Graphics 2001; CGF 21(4) 2002).
//!
//! At a sub-volume vertex x with refracted ray direction r and beam irradiance E_⊥ (flux
//! conserving, `illumination`), the radiance scattered toward the eye and reaching it is
//!     L_x = β(α) E_⊥ e^{−c l} V(x),   cos α = r · ω_eye,
//! (β the volume scattering function, m⁻¹ sr⁻¹; l = |x − eye|; ω_eye the unit direction from x
//! to the eye; V the shadow-map visibility of the vertex, 0 or 1), the thesis's
//! L_{P_i} exp(−c l_i). Inside a tetrahedron the interpolated quantity Q is linear,
//! Q(x) = Q₀ + g·(x − x₀), with the gradient g solved from the four vertex values here (per
//! band, a flat attribute). Which Q (`underwater.phase_at`, [`PhaseAt`]):
//!
//! - **`"fragment"` (default).** Q = E_⊥ e^{−c l} V at the vertices, and β per fragment: along
//!   one viewing ray ω_eye = −d is fixed and in the tetrahedron the beam direction is taken as
//!   its volume's mean direction r̄ (a flat attribute), so β(α) with cos α = −r̄·d is constant
//!   along the chord and ∫ β Q dt = β ∫ Q dt exactly. β comes from a table over α
//!   ([`super::phase_table`]). Measured against the reference with Petzold water (fig8a, fig8b)
//!   this is within a few per cent where the vertex form is ~20% too bright.
//! - **`"vertex"` (the thesis, §4.1 as published).** Q = L_x, β included at the vertices. A
//!   strongly forward-peaked β (Petzold: β(1°)/β(10°) ≈ 40) is then interpolated linearly
//!   between vertices that see the sun at different angles, and a tetrahedron holding a vertex
//!   near the eye's own refracted sun direction spreads that vertex's peak over its whole
//!   projection: the shafts come out too bright unless the cells and sample planes are refined.
//!
//! **Thickness d_i (GL 3.3 only).** The sum Σ L_i exp(−c l_i) d_i over the tetrahedra along a
//! pixel's ray is computed exactly for the linear interpolant: along the ray x = o + t d the
//! interpolant is Q(t) = Q_f + (g·d)(t − t_f), whose antiderivative F(t) = Q(t) t − (g·d) t²/2
//! the fragment shader evaluates on each face fragment from the interpolated Q (the rasteriser's
//! perspective-correct interpolation is exactly the 3D-linear one on a face), times β for
//! `"fragment"`. Back faces add +F(t_back), front faces −F(t_front) (additive blending, no depth
//! test, no culling), so each tetrahedron contributes ∫ L dt over its chord — the thickness is
//! t_back − t_front implicitly, with no per-pixel sorting. Faces beyond the scene's distance t_s
//! (G-buffer) are clamped to it, F(t_s) with Q(t_s) = Q + (g·d)(t_s − t): objects and the floor
//! end the shafts. A tetrahedron containing the eye has its front faces clipped; F(0) = 0, so its
//! back faces alone give ∫₀^{t_back}, exactly. Errors: (1) the linear interpolation of Q between
//! vertices (the discretisation the thesis makes: e^{−c l} and the shadow's edge are nonlinear,
//! and with `"vertex"` β(α) too), (2) shadows resolved per vertex only (a shadow edge is
//! blurred over one sub-volume), (3) float cancellation in F(t_b) − F(t_f) ~ ε L t (about 10⁻⁵
//! relative at t = 20 m), (4) for a tetrahedron crossing the near plane with the eye outside it,
//! the piece between the eye and the near plane (≤ `near`) is counted from 0, (5) with
//! `"fragment"`, β at the volume's mean beam direction rather than the local interpolated one.
use glam::{Mat3, Vec3};

use super::model::BandOptics;
use crate::gl::{Context, Geometry, GlError, Primitive};
use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::scene::camera::CameraFrame;
use crate::scene::PhaseAt;

/// The interpolated quantity Q at every sub-volume vertex (module docs): E_⊥ e^{−c l} V for
/// [`PhaseAt::Fragment`], β(α) E_⊥ e^{−c l} V for [`PhaseAt::Vertex`]; 4 bands of `group`
/// per vertex (vertex-major, zero past the last band).
pub fn vertex_radiance(
    verts: &SlabVertices,
    bands: &[BandOptics],
    group: usize,
    eye: &CameraFrame,
    phase_at: PhaseAt,
    visible: impl Fn(Vec3) -> f32,
) -> Vec<[f32; 4]> {
    (0..verts.count)
        .map(|v| {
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
        .collect()
}

/// The tetrahedra as separate vertices (position, Q, ∇Q as three vec4s, the volume's mean
/// beam direction r̄) and outward faces.
pub fn tetra_geometry(
    ctx: &Context,
    vols: &IlluminationVolumes,
    verts: &SlabVertices,
    radiance: &[[f32; 4]],
) -> Result<Geometry, GlError> {
    let tets = vols.tetrahedra();
    let n = tets.len();
    let (mut pos, mut l) = (Vec::with_capacity(12 * n), Vec::with_capacity(16 * n));
    let (mut gx, mut gy, mut gz) = (
        Vec::with_capacity(16 * n),
        Vec::with_capacity(16 * n),
        Vec::with_capacity(16 * n),
    );
    let mut beam = Vec::with_capacity(12 * n);
    let mut idx = Vec::with_capacity(12 * n);
    // Tetrahedra come 3 per slab in slab order (`volume * planes + slab`).
    let per_volume = 3 * vols.planes().len();
    let p = |v: u32| Vec3::from_slice(&verts.positions[3 * v as usize..3 * v as usize + 3]);
    for (ti, tet) in tets.iter().enumerate() {
        let rad = tet.map(|v| radiance[v as usize]);
        if rad.iter().all(|r| r.iter().all(|&x| x == 0.0)) {
            continue; // unlit (or wholly shadowed): contributes nothing
        }
        let x = tet.map(p);
        let (e1, e2, e3) = (x[1] - x[0], x[2] - x[0], x[3] - x[0]);
        let det = e1.dot(e2.cross(e3));
        let scale = e1.length() * e2.length() * e3.length();
        if det.is_nan() || det.abs() <= 1e-9 * scale {
            continue; // degenerate: zero volume, zero contribution
        }
        // Rows e_i: M g = ΔL, g = M⁻¹ ΔL.
        let inv = Mat3::from_cols(e1, e2, e3).transpose().inverse();
        let mut g = [[0.0f32; 4]; 3];
        for k in 0..4 {
            let dl = Vec3::new(rad[1][k] - rad[0][k], rad[2][k] - rad[0][k], rad[3][k] - rad[0][k]);
            let gk = inv * dl;
            for (axis, row) in g.iter_mut().enumerate() {
                row[k] = gk[axis];
            }
        }
        let base = (pos.len() / 3) as u32;
        let r = vols.mean_direction(ti / per_volume);
        for (c, xc) in x.iter().enumerate() {
            beam.extend(r.to_array());
            pos.extend(xc.to_array());
            l.extend(rad[c]);
            gx.extend(g[0]);
            gy.extend(g[1]);
            gz.extend(g[2]);
        }
        // Each face (i, j, k) wound so that its normal points away from the opposite vertex m.
        for [i, j, k, m] in [[0, 1, 2, 3], [0, 1, 3, 2], [0, 2, 3, 1], [1, 2, 3, 0]] {
            let nrm = (x[j] - x[i]).cross(x[k] - x[i]);
            let f = if nrm.dot(x[m] - x[i]) > 0.0 {
                [i, k, j]
            } else {
                [i, j, k]
            };
            idx.extend(f.map(|c| base + c as u32));
        }
    }
    Geometry::new(
        ctx,
        "sub-volume tetrahedra",
        Primitive::Triangles,
        &[
            (0, 3, &pos),
            (1, 4, &l),
            (2, 4, &gx),
            (3, 4, &gy),
            (4, 4, &gz),
            (5, 3, &beam),
        ],
        Some(&idx),
    )
}
