//! Tests of `shafts`: the faces' sums against the exact chord integrals.
use super::arrays::{tet_of, Arrays, TetAttrs};
use super::geometry::tetra_arrays;
use super::*;
use crate::scene::camera::{Camera, Projection};
use crate::surface::{HeightField, SurfaceMesh, Wave};
use glam::Mat4;
use glam::Vec2;

/// The faces' sum ±F along a ray, as the rasteriser and shafts.frag / shafts_pair.frag make it
/// (no scene, no β): every face the ray crosses, Q and ∇Q barycentric on it, back faces +F,
/// front faces −F; F = F_A − F_B on a face between two sub-volumes.
fn face_sum(parts: &[(Arrays, Arrays)], o: Vec3, d: Vec3) -> f64 {
    parts
        .iter()
        .map(|(a, b)| part_face_sum(a, o, d) + part_face_sum(b, o, d))
        .sum()
}

/// F of one tetrahedron's attributes `x` on face `f` at barycentrics (b1, b2), distance t
/// (a perspective camera at the ray's origin: ∇Q · d = slope / t).
fn antiderivative(x: &TetAttrs, f: &[u32], b1: f32, b2: f32, t: f32) -> f64 {
    let lerp =
        |a: &[f32]| (1.0 - b1 - b2) * a[4 * f[0] as usize] + b1 * a[4 * f[1] as usize] + b2 * a[4 * f[2] as usize];
    let (q, gd) = (lerp(&x.q), lerp(&x.slope) / t);
    let u = (t - x.beam[4 * f[0] as usize + 3]) as f64;
    q as f64 * u - 0.5 * gd as f64 * u * u
}

fn part_face_sum(a: &Arrays, o: Vec3, d: Vec3) -> f64 {
    let p = |i: u32| Vec3::from_slice(&a.pos[3 * i as usize..3 * i as usize + 3]);
    let mut sum = 0.0f64;
    for f in a.idx.chunks(3) {
        let [v0, v1, v2] = [f[0], f[1], f[2]].map(p);
        let (e1, e2) = (v1 - v0, v2 - v0);
        let n = e1.cross(e2);
        let den = -d.dot(n);
        if den.abs() < 1e-12 {
            continue;
        }
        let w = o - v0;
        let t = w.dot(n) / den;
        let b1 = -d.dot(w.cross(e2)) / den;
        let b2 = -d.dot(e1.cross(w)) / den;
        if t <= 0.0 || b1 < 0.0 || b2 < 0.0 || b1 + b2 > 1.0 {
            continue;
        }
        let mut val = antiderivative(&a.a, f, b1, b2, t);
        if !a.b.q.is_empty() {
            val -= antiderivative(&a.b, f, b1, b2, t);
        }
        // Outward normal toward the eye (den > 0 means n · d < 0): a front face.
        sum += if den > 0.0 { -val } else { val };
    }
    sum
}

/// The exact integral along the ray of the piecewise-linear Q of every drawn tetrahedron.
fn exact(vols: &IlluminationVolumes, verts: &SlabVertices, rad: &[[f32; 4]], vp: Mat4, o: Vec3, d: Vec3) -> f64 {
    let p = |v: u32| Vec3::from_slice(&verts.positions[3 * v as usize..3 * v as usize + 3]);
    let planes = vols.planes().len();
    let mut sum = 0.0;
    for (ti, tet) in vols.tetrahedra().iter().enumerate() {
        let factor = flux_conserving_factor(vols, ti / 3 / planes, ti / 3 % planes);
        let Some(x) = tet_of(tet, rad, factor, vp, &p) else {
            continue;
        };
        let c = tet.map(p);
        let (mut t0, mut t1) = (0.0f32, f32::INFINITY);
        for f in x.faces {
            let n = (c[f[1]] - c[f[0]]).cross(c[f[2]] - c[f[0]]);
            let (num, den) = ((c[f[0]] - o).dot(n), d.dot(n));
            if den.abs() < 1e-12 {
                if num < 0.0 {
                    t1 = -1.0;
                }
            } else if den > 0.0 {
                t1 = t1.min(num / den);
            } else {
                t0 = t0.max(num / den);
            }
        }
        if t1 > t0 {
            let q = |t: f32| {
                let y = o + d * t - c[0];
                x.q[0][0] + x.g[0][0] * y.x + x.g[1][0] * y.y + x.g[2][0] * y.z
            };
            sum += 0.5 * (q(t0) + q(t1)) as f64 * (t1 - t0) as f64;
        }
    }
    sum
}

/// Drawing the faces two tetrahedra share once (F(0, ∇Q_A − ∇Q_B)) and the sub-volumes' t₀
/// leave each ray's sum equal to the exact integral of the linear interpolant.
#[test]
fn face_sums_equal_the_chord_integrals() {
    // Foci from about 1 m down (1 / (A k² (1 − 1/n))): slabs below twist.
    let wave = Wave {
        amplitude: 0.1,
        wavelength: 1.0,
        direction: 0.4,
        phase: 0.3,
    };
    let mesh = SurfaceMesh::build(
        &HeightField::Waves(vec![wave]),
        0.0,
        Vec2::new(-1.0, -1.0),
        Vec2::new(1.0, 1.0),
        8,
        8,
    )
    .unwrap();
    let sun = Vec3::new(0.3, 0.2, 0.93).normalize();
    let vols = IlluminationVolumes::build(
        &mesh,
        sun,
        &[1.0],
        1.334,
        &[1.334],
        &[0.1],
        &[0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
    );
    let twisted = |t: usize, s: usize| vols.signed_area(t, s) * vols.signed_area(t, s + 1) < 0.0;
    assert!(
        (0..vols.volume_count()).any(|t| (1..6).any(|s| twisted(t, s))),
        "a focus"
    );
    let verts = vols.slab_vertices();
    // An arbitrary field, smooth in each volume and different in each (as E_⊥ is): Q at a
    // vertex from its position and its volume.
    let per_volume = 3 * vols.level_count();
    let rad: Vec<[f32; 4]> = (0..verts.count)
        .map(|v| {
            let x = Vec3::from_slice(&verts.positions[3 * v..3 * v + 3]);
            let volume = (v / per_volume) as f32;
            [
                1.0 + 0.5 * (3.0 * x.x).sin() + 0.3 * x.z + 0.2 * (1.7 * volume).sin(),
                0.0,
                0.0,
                0.0,
            ]
        })
        .collect();
    let keep = vec![true; vols.volume_count() * vols.planes().len()];
    let camera = Camera {
        projection: Projection::Perspective { fov_y: 1.2 },
        position: Vec3::new(0.2, -3.0, -1.4),
        look_at: Vec3::new(0.0, 0.0, -0.8),
        up: Vec3::Z,
        near: 0.05,
        far: 50.0,
    };
    let (eye, vp) = (camera.frame(1.0), camera.view_projection(1.0));
    let a = tetra_arrays(&vols, &verts, &rad, &keep, vp, &eye);
    assert!(
        a.iter().all(|(s, p)| [&s.a.beam, &p.a.beam, &p.b.beam]
            .iter()
            .all(|b| b.chunks(4).all(|b| b[3] > 1.0))),
        "t0 of every sub-volume its centre's distance"
    );
    let between: usize = a.iter().map(|(_, p)| p.idx.len() / 3).sum();
    assert!(between > 0, "faces between sub-volumes drawn once");
    let mut worst = 0.0f64;
    for k in 0..50 {
        let f = k as f32 / 50.0;
        let target = Vec3::new(
            -0.8 + 1.6 * f,
            0.5 * (7.0 * f).sin(),
            -0.2 - 2.6 * (3.0 * f).cos().abs(),
        );
        let d = (target - eye.position).normalize();
        let (got, want) = (
            face_sum(&a, eye.position, d),
            exact(&vols, &verts, &rad, vp, eye.position, d),
        );
        worst = worst.max((got - want).abs() / want.abs().max(1e-3));
    }
    eprintln!(
        "worst relative difference {worst}, {} faces",
        a.iter().map(|(s, p)| (s.idx.len() + p.idx.len()) / 3).sum::<usize>()
    );
    assert!(worst < 1e-3, "worst relative difference {worst}");
}
