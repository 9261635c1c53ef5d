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
//! and with `"vertex"` β(α) too; E_⊥ ∝ 1/A(d) interpolated linearly between two planes
//! overshoots the volume's flux wherever the cross-section's area changes, which
//! [`flux_conserving_factor`] corrects per sub-volume: a view along the beams went from 16% to
//! 3.1% relative RMSE with the presets' planes, fig8a and fig8b's Petzold shafts from 0.86% to
//! 0.82%), (2) shadows resolved per vertex only (a shadow edge is
//! blurred over one sub-volume), (3) float cancellation in F(t_b) − F(t_f) ~ ε L t (about 10⁻⁵
//! relative at t = 20 m; the order in which faces are blended changes the result at that
//! level), (4) for a tetrahedron crossing the near plane with the eye outside it,
//! the piece between the eye and the near plane (≤ `near`) is counted from 0, (5) with
//! `"fragment"`, β at the volume's mean beam direction rather than the local interpolated one.
//!
//! **Work (exact savings only).** The pass is bound by its fragments (llvmpipe: ~75% of the
//! render's CPU time is the rasteriser threads' shader code), several per tetrahedron a ray
//! crosses. [`tetra_geometry`] leaves out the tetrahedra of sub-volumes that [`super::cull`]
//! finds wholly off screen and tetrahedra wholly outside one clip plane (no fragment either
//! way, so the image is unchanged bit for bit; see there why there is no depth culling here):
//! fig8a draws 193 421 of 359 424. Not done: drawing a face shared by two tetrahedra of one
//! volume once, as F(0, ∇Q_A − ∇Q_B) = F_A − F_B (F is linear in Q and ∇Q; 9 faces a
//! sub-volume instead of 12, the shafts ~20% faster): it is exact in real arithmetic, but the
//! per-pixel sum is a difference of terms ~Q t, so regrouping it moves the image by the
//! method's own rounding (5·10⁻⁶ relative RMSE on fig8a, and up to 11% on a few pixels of a
//! coarse grid where a sliver tetrahedron has |∇Q| ~ 10³ m⁻¹).
//! The vertices' Q is only evaluated where a drawn tetrahedron uses them.
use glam::{Mat3, Mat4, Vec3};

use super::model::BandOptics;
use crate::gl::{Context, Geometry, GlError, Primitive};
use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::scene::camera::CameraFrame;
use crate::scene::PhaseAt;

/// The interpolated quantity Q at every sub-volume vertex (module docs): E_⊥ e^{−c l} V for
/// [`PhaseAt::Fragment`], β(α) E_⊥ e^{−c l} V for [`PhaseAt::Vertex`]; 4 bands of `group`
/// per vertex (vertex-major, zero past the last band). Vertices with `needed(v)` false (no
/// drawn tetrahedron uses them, [`super::cull`]) get 0 without being evaluated.
pub fn vertex_radiance(
    verts: &SlabVertices,
    bands: &[BandOptics],
    group: usize,
    eye: &CameraFrame,
    phase_at: PhaseAt,
    visible: impl Fn(Vec3) -> f32,
    needed: impl Fn(usize) -> bool,
) -> Vec<[f32; 4]> {
    (0..verts.count)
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
        .collect()
}

/// A tetrahedron to draw: its GL vertex indices, Q at them, ∇Q (rows x, y, z; 4 bands) and its
/// four faces wound outward (local corners).
struct Tet {
    corners: [u32; 4],
    q: [[f32; 4]; 4],
    g: [[f32; 4]; 3],
    faces: [[usize; 3]; 4],
}

/// The vertex arrays of [`tetra_geometry`].
#[derive(Default)]
struct Arrays {
    pos: Vec<f32>,
    q: Vec<f32>,
    gx: Vec<f32>,
    gy: Vec<f32>,
    gz: Vec<f32>,
    beam: Vec<f32>,
    idx: Vec<u32>,
}

impl Arrays {
    /// Appends a vertex at `x` with Q `q`, gradient `g` and beam direction `r`; its index.
    fn vertex(&mut self, x: Vec3, q: [f32; 4], g: &[[f32; 4]; 3], r: Vec3) -> u32 {
        let i = (self.pos.len() / 3) as u32;
        self.pos.extend(x.to_array());
        self.q.extend(q);
        self.gx.extend(g[0]);
        self.gy.extend(g[1]);
        self.gz.extend(g[2]);
        self.beam.extend(r.to_array());
        i
    }
}

/// The tetrahedra as separate vertices (position, Q, ∇Q as three vec4s, the volume's mean
/// beam direction r̄) and outward faces. Only tetrahedra that can add to a pixel are drawn
/// ([`super::cull`]): of the sub-volumes with `keep[volume * planes + slab]`, those not wholly
/// outside one clip plane of `view_projection`, not unlit and not degenerate.
pub fn tetra_geometry(
    ctx: &Context,
    vols: &IlluminationVolumes,
    verts: &SlabVertices,
    radiance: &[[f32; 4]],
    keep: &[bool],
    view_projection: Mat4,
) -> Result<Geometry, GlError> {
    let tets = vols.tetrahedra();
    let n = tets.len();
    let mut out = Arrays::default();
    // Tetrahedra come 3 per slab in slab order (`volume * planes + slab`).
    let per_volume = 3 * vols.planes().len();
    let p = |v: u32| Vec3::from_slice(&verts.positions[3 * v as usize..3 * v as usize + 3]);
    let mut drawn = 0;
    let mut factor = (usize::MAX, 1.0);
    for (ti, tet) in tets.iter().enumerate() {
        if factor.0 != ti / 3 && keep[ti / 3] {
            let planes = vols.planes().len();
            factor = (ti / 3, flux_conserving_factor(vols, ti / 3 / planes, ti / 3 % planes));
        }
        let Some(x) = tet_of(tet, ti, radiance, factor.1, keep, view_projection, &p) else {
            continue;
        };
        let base = vertices(&x, &mut out, vols.mean_direction(ti / per_volume), &p);
        for f in x.faces {
            out.idx.extend(f.map(|c| base + c as u32));
        }
        drawn += 1;
    }
    log::debug!("shafts: {drawn} of {n} tetrahedra drawn");
    Geometry::new(
        ctx,
        "sub-volume tetrahedra",
        Primitive::Triangles,
        &[
            (0, 3, &out.pos),
            (1, 4, &out.q),
            (2, 4, &out.gx),
            (3, 4, &out.gy),
            (4, 4, &out.gz),
            (5, 3, &out.beam),
        ],
        Some(&out.idx),
    )
}

/// Tetrahedron `ti` (GL vertex indices `tet`) when it can add to a pixel: its Q, ∇Q and
/// outward faces ([`tetra_geometry`]).
fn tet_of(
    tet: &[u32; 4],
    ti: usize,
    radiance: &[[f32; 4]],
    factor: f32,
    keep: &[bool],
    view_projection: Mat4,
    p: &impl Fn(u32) -> Vec3,
) -> Option<Tet> {
    if !keep[ti / 3] {
        return None; // wholly off screen (super::cull)
    }
    // Q × the sub-volume's flux-conserving factor (flux_conserving_factor).
    let rad = tet.map(|v| radiance[v as usize].map(|q| q * factor));
    if rad.iter().all(|r| r.iter().all(|&x| x == 0.0)) {
        return None; // unlit (or wholly shadowed): contributes nothing
    }
    let x = tet.map(p);
    let clip = x.map(|c| view_projection * c.extend(1.0));
    if (0..3).any(|a| clip.iter().all(|c| c[a] > c.w) || clip.iter().all(|c| c[a] < -c.w)) {
        return None; // wholly outside one clip plane: no fragment
    }
    let (e1, e2, e3) = (x[1] - x[0], x[2] - x[0], x[3] - x[0]);
    let det = e1.dot(e2.cross(e3));
    let scale = e1.length() * e2.length() * e3.length();
    if det.is_nan() || det.abs() <= 1e-9 * scale {
        return None; // degenerate: zero volume, zero contribution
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
    // Each face (i, j, k) wound so that its normal points away from the opposite vertex m.
    let faces = [[0, 1, 2, 3], [0, 1, 3, 2], [0, 2, 3, 1], [1, 2, 3, 0]].map(|[i, j, k, m]| {
        let nrm = (x[j] - x[i]).cross(x[k] - x[i]);
        if nrm.dot(x[m] - x[i]) > 0.0 {
            [i, k, j]
        } else {
            [i, j, k]
        }
    });
    Some(Tet {
        corners: *tet,
        q: rad,
        g,
        faces,
    })
}

/// Appends the four vertices of `tet` (beam direction `r`); the first one's index.
fn vertices(tet: &Tet, out: &mut Arrays, r: Vec3, p: &impl Fn(u32) -> Vec3) -> u32 {
    let first = out.vertex(p(tet.corners[0]), tet.q[0], &tet.g, r);
    for c in 1..4 {
        out.vertex(p(tet.corners[c]), tet.q[c], &tet.g, r);
    }
    first
}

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
pub fn flux_conserving_factor(vols: &IlluminationVolumes, t: usize, s: usize) -> f32 {
    use crate::illumination::{clamp_area, signed_area_xy};
    let tri = vols.volume_triangle(t).map(|v| v as usize);
    let top = vols.signed_area(t, 0);
    let area = |u: f32| {
        let p = tri.map(|v| vols.level_position(v, s).lerp(vols.level_position(v, s + 1), u));
        signed_area_xy(p[0], p[1], p[2]).abs()
    };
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
