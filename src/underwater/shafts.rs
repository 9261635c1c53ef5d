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
//! interpolant is Q(t) = Q_f + (g·d)(t − t_f), whose antiderivative F(t) = Q(t)(t − t₀) −
//! (g·d)(t − t₀)²/2 (any t₀ common to the tetrahedron's faces on the ray) the fragment shader
//! evaluates on each face fragment from the interpolated Q (the rasteriser's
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
//! blurred over one sub-volume), (3) float cancellation in F(t_b) − F(t_f), kept small by
//! the reference distance t₀ (terms ~ε Q × the sub-volume's size, not its distance; faces
//! beyond the scene add exactly 0 where t₀ = t_s; `reference_distance`); the order in which
//! faces are blended changes the result at the 10⁻⁶ level, (4) for a tetrahedron crossing
//! the near plane with the eye outside it, the piece between the eye and the near plane
//! (≤ `near`) is counted from 0, (5) with `"fragment"`, β at the volume's mean beam direction
//! rather than the local interpolated one.
//!
//! **Work (exact savings only).** The pass is bound by its fragments (llvmpipe: ~75% of the
//! render's CPU time is the rasteriser threads' shader code), several per tetrahedron a ray
//! crosses. [`tetra_geometry`] leaves out the tetrahedra of sub-volumes that [`super::cull`]
//! finds wholly off screen and tetrahedra wholly outside one clip plane (no fragment either
//! way, so the image is unchanged bit for bit; see there why there is no depth culling here):
//! fig8a draws 193 421 of 359 424. A face two drawn tetrahedra share is drawn once
//! ([`tetra_geometry`]): within a sub-volume (its two diagonal cuts, fig8a 128 138 faces) and
//! between the sub-volumes of neighbouring volumes in one slab (their side quads, fig8a
//! 190 453 faces, which carry both tetrahedra's attributes: `shafts_pair.frag`). Where a slab
//! holds a focus the prism twists and its tetrahedra overlap, and past a focus neighbouring
//! volumes overlap: a "shared" face then has both tetrahedra on one side and stays two faces
//! (merging them there was the 11%-on-a-few-pixels error of an earlier attempt;
//! `face_sums_equal_the_chord_integrals` has such slabs and fails at 0.76 without the test).
//! ∇Q · d comes from the interpolated ∇Q · (x − eye) ([`Slope`]): 4 floats a vertex instead of
//! a flat 12. Measured (fig8a, 640×480, llvmpipe, bench medians): shafts 1.93 s → 1.72 s with
//! β indexed by √(|r − ω|/2) (no atan), → 1.65 s with one filtered fetch, → ~1.35 s with the
//! diagonal cuts drawn once, → ~1.1–1.2 s with the side quads drawn once (fragments 71.7 M →
//! 46.2 M: a nearly horizontal ray crosses side quads far more often than anything else, 71%
//! of the fragments were on them; a face between two sub-volumes costs ~1.5 faces of one,
//! two β fetches, and the arrays' CPU side grew ~170 → ~250 ms); the image moved by
//! 5·10⁻⁶, then 4·10⁻⁷ relative RMSE. Of the ~1.1 s, ~0.28 s is per triangle (the time at
//! 160×120) and the rest per fragment (~17 ns a fragment at 1280×960).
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

/// A tetrahedron to draw: its GL vertex indices, Q at them, ∇Q (rows x, y, z; 4 bands) and its
/// four faces wound outward (local corners).
struct Tet {
    corners: [u32; 4],
    q: [[f32; 4]; 4],
    g: [[f32; 4]; 3],
    faces: [[usize; 3]; 4],
}

impl Tet {
    /// The (unnormalised) outward normal of face `f`.
    fn normal(&self, f: usize, p: &impl Fn(u32) -> Vec3) -> Vec3 {
        let [i, j, k] = self.faces[f].map(|c| p(self.corners[c]));
        (j - i).cross(k - i)
    }

    /// The face whose corners are the GL vertices `key` (ascending).
    fn face_with(&self, key: [u32; 3]) -> Option<usize> {
        self.faces
            .iter()
            .position(|f| sorted(f.map(|c| self.corners[c])) == key)
    }
}

/// One tetrahedron's attributes at face vertices: Q, its slope toward the vertex
/// ∇Q · (x − eye) (∇Q · forward for an orthographic camera; see [`Slope`]), and its volume's
/// mean beam direction r̄ with its sub-volume's reference distance t₀.
#[derive(Default)]
struct TetAttrs {
    q: Vec<f32>,
    slope: Vec<f32>,
    beam: Vec<f32>,
}

impl TetAttrs {
    fn with_capacity(vertices: usize) -> TetAttrs {
        TetAttrs {
            q: Vec::with_capacity(4 * vertices),
            slope: Vec::with_capacity(4 * vertices),
            beam: Vec::with_capacity(4 * vertices),
        }
    }

    fn push(&mut self, q: [f32; 4], slope: [f32; 4], beam: [f32; 4]) {
        self.q.extend(q);
        self.slope.extend(slope);
        self.beam.extend(beam);
    }
}

/// ∇Q · d along a viewing ray from the rasteriser's interpolation. Along the ray x = o + t d
/// through a face point x, ∇Q · d = ∇Q · (x − o) / t, and ∇Q · (x − o) is affine in x, so
/// interpolated from the face's vertices (perspective-correct interpolation is the linear one
/// on the face in 3D) it is exact: one interpolated vec4 instead of a flat 3 × 4 gradient
/// (fewer bytes a vertex and fewer inputs a triangle), and the fragment divides by its t. For
/// an orthographic camera d is the forward axis everywhere and ∇Q · d itself is the attribute.
#[derive(Clone, Copy)]
struct Slope {
    eye: Vec3,
    forward: Option<Vec3>,
}

impl Slope {
    fn new(eye: &CameraFrame) -> Slope {
        Slope {
            eye: eye.position,
            forward: eye.orthographic.then_some(eye.forward),
        }
    }

    /// The attribute of gradient `g` (rows x, y, z) at the vertex `x`.
    fn at(&self, g: &[[f32; 4]; 3], x: Vec3) -> [f32; 4] {
        let v = self.forward.unwrap_or(x - self.eye);
        std::array::from_fn(|k| g[0][k] * v.x + g[1][k] * v.y + g[2][k] * v.z)
    }
}

/// Face vertex arrays: positions, the attributes of the tetrahedron `a` a face bounds and, for
/// a face between two sub-volumes drawn once ([`tetra_geometry`]), those of the tetrahedron `b`
/// on its other side (empty otherwise), and the triangles.
struct Arrays {
    slope: Slope,
    pos: Vec<f32>,
    a: TetAttrs,
    b: TetAttrs,
    idx: Vec<u32>,
}

impl Arrays {
    fn with_capacity(slope: Slope, vertices: usize, indices: usize, pairs: bool) -> Arrays {
        Arrays {
            slope,
            pos: Vec::with_capacity(3 * vertices),
            a: TetAttrs::with_capacity(vertices),
            b: TetAttrs::with_capacity(if pairs { vertices } else { 0 }),
            idx: Vec::with_capacity(indices),
        }
    }

    /// Appends a vertex at `x` with Q `q`, gradient `g`, beam direction and t₀ `beam`; its index.
    fn vertex(&mut self, x: Vec3, q: [f32; 4], g: &[[f32; 4]; 3], beam: [f32; 4]) -> u32 {
        let i = (self.pos.len() / 3) as u32;
        self.pos.extend(x.to_array());
        self.a.push(q, self.slope.at(g, x), beam);
        i
    }

    /// Appends tetrahedron B's attributes at the last vertex (at `x`).
    fn other(&mut self, x: Vec3, q: [f32; 4], g: &[[f32; 4]; 3], beam: [f32; 4]) {
        self.b.push(q, self.slope.at(g, x), beam);
    }
}

/// The shafts' geometry: faces of one tetrahedron (`glsl/underwater/shafts.vert`) and faces
/// between two sub-volumes drawn once (`shafts_pair.vert`), one geometry a part each.
pub struct TetraGeometry {
    pub single: Vec<Geometry>,
    pub pairs: Vec<Geometry>,
}

/// The tetrahedra as vertices (position, Q, ∇Q as three vec4s, the volume's mean beam
/// direction r̄ with the sub-volume's t₀) and outward faces. Only tetrahedra that can add to a
/// pixel are drawn ([`super::cull`]): of the sub-volumes with `keep[volume * planes + slab]`,
/// those not wholly outside one clip plane of `view_projection`, not unlit and not degenerate.
///
/// **Faces drawn once.** A face two drawn tetrahedra A and B share, with A and B on its two
/// sides (outward normals opposed), adds F_A(t) − F_B(t) along a ray crossing it from B into
/// A or the opposite: drawn once, oriented outward of A, it gives both terms.
/// - *Within a sub-volume* (the prism's two diagonal cuts): F is linear in (Q, ∇Q) for the
///   common t₀ and Q_A = Q_B on the face (the same vertex values), so the face carries
///   F(Q_A − Q_B, ∇Q_A − ∇Q_B) = F(0, ∇Q_A − ∇Q_B) in the single-tetrahedron layout: 10 faces
///   are drawn a sub-volume instead of 12 (fig8a 640×480: shafts −20%).
/// - *Between the sub-volumes of two neighbouring volumes in one slab* (their shared side
///   quads: the diagonal rule splits them the same way, `illumination::topology`): Q differs
///   (each volume has its own flux and cross-section, and its own flux-conserving factor), as
///   do t₀ and r̄, so the face carries both tetrahedra's attributes (`pairs`) and the fragment
///   evaluates β_A F_A − β_B F_B. A ray nearly horizontal crosses side quads far more often
///   than anything else (fig8a: 71% of the fragments were on side faces), so this halves the
///   bulk of the work.
///
/// Where a slab holds a focus the prism twists and its tetrahedra overlap, and past a focus
/// neighbouring volumes overlap: there both tetrahedra lie on one side of the "shared" face and
/// it stays two faces (merging them there was the 11%-on-a-few-pixels error of an earlier
/// attempt; `face_sums_equal_the_chord_integrals` has such slabs).
pub fn tetra_geometry(
    ctx: &Context,
    vols: &IlluminationVolumes,
    verts: &SlabVertices,
    radiance: &[[f32; 4]],
    keep: &[bool],
    view_projection: Mat4,
    eye: &CameraFrame,
) -> Result<TetraGeometry, GlError> {
    let parts = tetra_arrays(vols, verts, radiance, keep, view_projection, eye);
    // One geometry a part (a draw each) rather than one joined copy of ~100 MB.
    let mut out = TetraGeometry {
        single: Vec::new(),
        pairs: Vec::new(),
    };
    for (single, pairs) in &parts {
        for (a, list) in [(single, &mut out.single), (pairs, &mut out.pairs)] {
            if a.idx.is_empty() {
                continue;
            }
            let mut attrs = vec![
                (0, 3, a.pos.as_slice()),
                (1, 4, &a.a.q),
                (2, 4, &a.a.slope),
                (3, 4, &a.a.beam),
            ];
            if !a.b.q.is_empty() {
                attrs.extend([(4, 4, a.b.q.as_slice()), (5, 4, &a.b.slope), (6, 4, &a.b.beam)]);
            }
            list.push(Geometry::new(
                ctx,
                "sub-volume tetrahedra",
                Primitive::Triangles,
                &attrs,
                Some(&a.idx),
            )?);
        }
    }
    Ok(out)
}

/// What a sub-volume's tetrahedra need of the whole mesh to find their neighbours.
struct Mesh<'a> {
    vols: &'a IlluminationVolumes,
    tets: Vec<[u32; 4]>,
    planes: usize,
    levels: usize,
    /// The volume across each edge (corners k, k + 1 mod 3) of every volume's triangle.
    across: Vec<[Option<u32>; 3]>,
}

impl Mesh<'_> {
    /// The sub-volume across side face `face` of `tet` (of sub-volume `sv`) and the face's
    /// corners there (GL vertex indices, in the face's order: the same surface vertices and
    /// levels), or `None` for a top, bottom or diagonal face or one on the mesh's boundary.
    fn across(&self, sv: usize, tet: &Tet, face: &[usize; 3]) -> Option<(usize, [u32; 3])> {
        let gl = face.map(|c| tet.corners[c]);
        let corner = gl.map(|v| v as usize % 3);
        // A side face has two of the three corners of the volume's triangle.
        let (lo, hi) = (corner.iter().min()?, corner.iter().max()?);
        if corner.contains(&(3 - lo - hi)) || lo == hi {
            return None;
        }
        let edge = if (*lo, *hi) == (0, 2) { 2 } else { *lo };
        let t = sv / self.planes;
        let other = self.across[t][edge]? as usize;
        let (tri, tri_b) = (self.vols.volume_triangle(t), self.vols.volume_triangle(other));
        let map = |v: u32| {
            let level = v as usize / 3 % self.levels;
            let c = tri_b
                .iter()
                .position(|&x| x == tri[v as usize % 3])
                .expect("a shared edge's vertex");
            ((other * self.levels + level) * 3 + c) as u32
        };
        Some((other * self.planes + sv % self.planes, gl.map(map)))
    }
}

/// The vertex arrays and faces of [`tetra_geometry`] in parts (one a core, sub-volumes in
/// order): (faces of one tetrahedron, faces between two sub-volumes).
fn tetra_arrays(
    vols: &IlluminationVolumes,
    verts: &SlabVertices,
    radiance: &[[f32; 4]],
    keep: &[bool],
    view_projection: Mat4,
    eye: &CameraFrame,
) -> Vec<(Arrays, Arrays)> {
    let n = 3 * vols.slab_count();
    // Tetrahedra come 3 per slab in slab order (`volume * planes + slab`).
    let planes = vols.planes().len();
    let p = |v: u32| Vec3::from_slice(&verts.positions[3 * v as usize..3 * v as usize + 3]);
    let mut edges = std::collections::HashMap::new();
    let mut across = vec![[None; 3]; vols.volume_count()];
    for t in 0..vols.volume_count() {
        let tri = vols.volume_triangle(t);
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if let Some((u, l)) = edges.insert((a.min(b), a.max(b)), (t, k)) {
                across[u][l] = Some(t as u32);
                across[t][k] = Some(u as u32);
            }
        }
    }
    let tets = vols.tetrahedra();
    // Per kept sub-volume its flux-conserving factor and beam (r̄, t₀), used by its own faces
    // and by its neighbours' faces between them.
    let per_slab = crate::parallel::map_ranges(n / 3, 4096, |range| {
        range
            .map(|sv| {
                if !keep[sv] {
                    return (1.0, [0.0; 4]);
                }
                let r = vols.mean_direction(sv / planes);
                let t0 = reference_distance(&tets[3 * sv..3 * sv + 3], eye, view_projection, &p);
                (
                    flux_conserving_factor(vols, sv / planes, sv % planes),
                    [r.x, r.y, r.z, t0],
                )
            })
            .collect::<Vec<_>>()
    })
    .concat();
    let slope = Slope::new(eye);
    let mesh = Mesh {
        vols,
        tets,
        planes,
        levels: vols.level_count(),
        across,
    };
    let tets = &mesh.tets;
    // Sub-volumes in one contiguous range a core, each range its own arrays (uploaded apart).
    let parts = crate::parallel::map_ranges(n / 3, 2048, |range| {
        let mut out = Arrays::with_capacity(slope, range.len() * 12, range.len() * 15, false);
        let mut pairs = Arrays::with_capacity(slope, range.len() * 9, range.len() * 9, true);
        let (mut drawn, mut merged, mut between) = (0, 0, 0);
        let mut shared: Vec<(usize, usize, usize)> = Vec::with_capacity(3);
        let mut beyond: Vec<(usize, Tet)> = Vec::with_capacity(6);
        for sv in range {
            let prism = &tets[3 * sv..3 * sv + 3];
            if !keep[sv] {
                continue; // wholly off screen (super::cull)
            }
            let x: [Option<Tet>; 3] =
                std::array::from_fn(|k| tet_of(&prism[k], radiance, per_slab[sv].0, view_projection, &p));
            if x.iter().all(Option::is_none) {
                continue;
            }
            let beam = per_slab[sv].1;
            // Faces shared by two drawn tetrahedra: (owner a, its face, the other b), and which
            // faces of each tetrahedron are drawn as one of those instead of on their own.
            shared.clear();
            let mut merged_face = [[false; 4]; 3];
            for a in 0..3 {
                for b in a + 1..3 {
                    let (Some(ta), Some(tb)) = (&x[a], &x[b]) else { continue };
                    for (fa, face) in ta.faces.iter().enumerate() {
                        let Some(fb) = tb.face_with(sorted(face.map(|c| ta.corners[c]))) else {
                            continue;
                        };
                        // Only where A and B lie on the face's two sides (outward normals opposed):
                        // in a slab holding a focus the prism twists and its tetrahedra overlap.
                        if ta.normal(fa, &p).dot(tb.normal(fb, &p)) < 0.0 {
                            shared.push((a, fa, b));
                            merged_face[a][fa] = true;
                            merged_face[b][fb] = true;
                        }
                    }
                }
            }
            // The tetrahedra across the side faces that the faces between are drawn with.
            beyond.clear();
            for (t, tet) in x.iter().enumerate() {
                let Some(tet) = tet else { continue };
                let mut base = None;
                for (f, face) in tet.faces.iter().enumerate() {
                    if merged_face[t][f] {
                        continue;
                    }
                    let here = face.map(|c| tet.corners[c]);
                    let pair = mesh.across(sv, tet, face).and_then(|(other, there)| {
                        if !keep[other] {
                            return None;
                        }
                        let k = (0..3).find(|&k| there.iter().all(|v| tets[3 * other + k].contains(v)))?;
                        let tet_b = &tets[3 * other + k];
                        if !drawable(tet_b, radiance, per_slab[other].0, view_projection, &p) {
                            return None;
                        }
                        // Only where A and B lie on the face's two sides: past a focus
                        // neighbouring volumes overlap. Decided from the face's corners in the
                        // lower sub-volume's order, so that both sub-volumes decide alike.
                        let key = sorted(if sv < other { here } else { there });
                        let [a, b, c] = key.map(p);
                        let n = (b - a).cross(c - a);
                        let side = |t: &[u32; 4], f: &[u32; 3]| {
                            let m = t.iter().find(|v| !f.contains(v)).expect("a fourth corner");
                            n.dot(p(*m) - a)
                        };
                        let (sa, sb) = (side(&tet.corners, &here), side(tet_b, &there));
                        ((sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0)).then_some((other, 3 * other + k, there))
                    });
                    match pair {
                        // Drawn by the sub-volume with the smaller index, skipped by the other.
                        Some((other, k, there)) => {
                            if sv < other {
                                let at = beyond.iter().position(|(i, _)| *i == k).unwrap_or_else(|| {
                                    let tb = tet_of(&tets[k], radiance, per_slab[other].0, view_projection, &p)
                                        .expect("drawable");
                                    beyond.push((k, tb));
                                    beyond.len() - 1
                                });
                                let tb = &beyond[at].1;
                                let bb = per_slab[other].1;
                                for (c, v) in face.iter().zip(there) {
                                    let kb = tb.corners.iter().position(|&x| x == v).expect("a corner of B");
                                    let x = p(tet.corners[*c]);
                                    let i = pairs.vertex(x, tet.q[*c], &tet.g, beam);
                                    pairs.other(x, tb.q[kb], &tb.g, bb);
                                    pairs.idx.push(i);
                                }
                                between += 1;
                            }
                        }
                        None => {
                            let first = *base.get_or_insert_with(|| vertices(tet, &mut out, beam, &p));
                            out.idx.extend(face.map(|c| first + c as u32));
                        }
                    }
                }
                drawn += 1;
            }
            for &(a, fa, b) in &shared {
                let (ta, tb) = (x[a].as_ref().expect("drawn"), x[b].as_ref().expect("drawn"));
                let mut dg = ta.g;
                for (row, rb) in dg.iter_mut().zip(tb.g) {
                    for (v, vb) in row.iter_mut().zip(rb) {
                        *v -= vb;
                    }
                }
                let face = ta.faces[fa].map(|c| out.vertex(p(ta.corners[c]), [0.0; 4], &dg, beam));
                out.idx.extend(face);
                merged += 1;
            }
        }
        ((out, pairs), drawn, merged, between)
    });
    let drawn: usize = parts.iter().map(|p| p.1).sum();
    let merged: usize = parts.iter().map(|p| p.2).sum();
    let between: usize = parts.iter().map(|p| p.3).sum();
    log::debug!(
        "shafts: {drawn} of {n} tetrahedra drawn, {merged} faces within and {between} between sub-volumes drawn once"
    );
    parts.into_iter().map(|p| p.0).collect()
}

/// A face's vertex indices in ascending order (to find a face two tetrahedra share).
fn sorted(mut f: [u32; 3]) -> [u32; 3] {
    f.sort_unstable();
    f
}

/// The reference distance t₀ of a sub-volume's antiderivative F(t) = Q(t)(t − t₀) −
/// (∇Q·d)(t − t₀)²/2 (glsl/underwater/shafts_common.glsl): any t₀ common to a tetrahedron's faces
/// gives the same chord integral F(t_back) − F(t_front), and one near the sub-volume keeps the
/// terms ~Q × its size instead of ~Q × its distance (the per-pixel sum is a difference of
/// them: float cancellation ε Q t² |∇Q| / |∫Q|). The distance from the eye to the mean of the
/// sub-volume's tetrahedron corners; 0 where a corner lies in front of the near plane (or
/// behind the eye), where clipping removes front faces and the back faces alone must give
/// ∫₀^{t_back}, F(0) = 0.
fn reference_distance(prism: &[[u32; 4]], eye: &CameraFrame, view_projection: Mat4, p: &impl Fn(u32) -> Vec3) -> f32 {
    let corners = prism.iter().flatten().map(|&v| p(v));
    let mut sum = Vec3::ZERO;
    let mut count = 0.0;
    for c in corners {
        let h = view_projection * c.extend(1.0);
        if h.z < -h.w {
            return 0.0;
        }
        sum += c;
        count += 1.0;
    }
    let centre = sum / count;
    if eye.orthographic {
        (centre - eye.position).dot(eye.forward)
    } else {
        (centre - eye.position).length()
    }
}

/// The tetrahedron with GL vertex indices `tet` when it can add to a pixel: its Q, ∇Q and
/// outward faces ([`tetra_geometry`]).
fn tet_of(
    tet: &[u32; 4],
    radiance: &[[f32; 4]],
    factor: f32,
    view_projection: Mat4,
    p: &impl Fn(u32) -> Vec3,
) -> Option<Tet> {
    if !drawable(tet, radiance, factor, view_projection, p) {
        return None;
    }
    // Q × the sub-volume's flux-conserving factor (flux_conserving_factor).
    let rad = tet.map(|v| radiance[v as usize].map(|q| q * factor));
    let x = tet.map(p);
    let (e1, e2, e3) = (x[1] - x[0], x[2] - x[0], x[3] - x[0]);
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

/// Whether the tetrahedron with GL vertex indices `tet` can add to a pixel ([`tet_of`] gives
/// it then): lit, not wholly outside one clip plane, not degenerate.
fn drawable(
    tet: &[u32; 4],
    radiance: &[[f32; 4]],
    factor: f32,
    view_projection: Mat4,
    p: &impl Fn(u32) -> Vec3,
) -> bool {
    if tet
        .iter()
        .all(|&v| radiance[v as usize].iter().all(|&q| q * factor == 0.0))
    {
        return false; // unlit (or wholly shadowed): contributes nothing
    }
    let x = tet.map(p);
    let clip = x.map(|c| view_projection * c.extend(1.0));
    if (0..3).any(|a| clip.iter().all(|c| c[a] > c.w) || clip.iter().all(|c| c[a] < -c.w)) {
        return false; // wholly outside one clip plane: no fragment
    }
    let (e1, e2, e3) = (x[1] - x[0], x[2] - x[0], x[3] - x[0]);
    let det = e1.dot(e2.cross(e3));
    let scale = e1.length() * e2.length() * e3.length();
    !(det.is_nan() || det.abs() <= 1e-9 * scale) // else degenerate: zero volume, zero contribution
}

/// Appends the four vertices of `tet` (beam direction and t₀ `beam`); the first one's index.
fn vertices(tet: &Tet, out: &mut Arrays, beam: [f32; 4], p: &impl Fn(u32) -> Vec3) -> u32 {
    let first = out.vertex(p(tet.corners[0]), tet.q[0], &tet.g, beam);
    for c in 1..4 {
        out.vertex(p(tet.corners[c]), tet.q[c], &tet.g, beam);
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
#[path = "shafts_tests.rs"]
mod tests;
