//! The shafts' geometry: every drawn tetrahedron's faces, a face two of them share drawn once
//! (`super`'s module docs, "Work").
use glam::{Mat4, Vec3};

use super::arrays::{drawable, reference_distance, sorted, tet_of, vertices, Arrays, Slope, Tet};
use super::flux_conserving_factor;
use crate::gl::{Context, Geometry, GlError, Primitive};
use crate::illumination::{IlluminationVolumes, SlabVertices};
use crate::scene::camera::CameraFrame;

/// The shafts' geometry: faces of one tetrahedron (`glsl/underwater/shafts.vert`) and faces
/// between two sub-volumes drawn once (`shafts_pair.vert`), one geometry a part each.
pub(in crate::underwater) struct TetraGeometry {
    /// Faces of one tetrahedron (`shafts.vert`).
    pub(in crate::underwater) single: Vec<Geometry>,
    /// Faces between two sub-volumes (`shafts_pair.vert`).
    pub(in crate::underwater) pairs: Vec<Geometry>,
}

/// The tetrahedra as vertices (position, Q, its slope ∇Q · (x − eye), the volume's mean beam
/// direction r̄ with the sub-volume's t₀; twice for a face between two sub-volumes) and outward
/// faces. Only tetrahedra that can add to a pixel are drawn (`water_light::cull`): of
/// the sub-volumes with `keep[volume * planes + slab]`, those not wholly outside one clip plane
/// of `view_projection`, not unlit and not degenerate.
///
/// **Faces drawn once.** A face two drawn tetrahedra A and B share, with A and B on its two
/// sides (outward normals opposed), adds F_A(t) − F_B(t) along a ray crossing it from B into
/// A or the opposite: drawn once, oriented outward of A, it gives both terms.
/// - *Within a sub-volume* (the prism's two diagonal cuts): F is linear in (Q, ∇Q) for the
///   common t₀ and Q_A = Q_B on the face (the same vertex values), so the face carries
///   F(Q_A − Q_B, ∇Q_A − ∇Q_B) = F(0, ∇Q_A − ∇Q_B) in the single-tetrahedron layout: 10 faces
///   are drawn a sub-volume instead of 12.
/// - *Between the sub-volumes of two neighbouring volumes in one slab* (their shared side
///   quads: the diagonal rule splits them the same way, `illumination::topology`): Q differs
///   (each volume has its own flux and cross-section, and its own flux-conserving factor), as
///   do t₀ and r̄, so the face carries both tetrahedra's attributes (`pairs`) and the fragment
///   evaluates β_A F_A − β_B F_B. A ray nearly horizontal crosses side quads far more often
///   than anything else, so this halves the bulk of the work.
///
/// Where a slab holds a focus the prism twists and its tetrahedra overlap, and past a focus
/// neighbouring volumes overlap: there both tetrahedra lie on one side of the "shared" face and
/// it stays two faces (`face_sums_equal_the_chord_integrals` has such slabs).
pub(in crate::underwater) fn tetra_geometry(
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
pub(super) fn tetra_arrays(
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
