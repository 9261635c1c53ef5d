//! The Utah teapot tessellated from Newell's 32 bicubic Bézier patches, with analytic
//! normals oriented outward.
use glam::Vec3;

use super::TriangleMesh;

/// Newell's patches, embedded (see `assets/models/README.md`).
const TEAPOT_PATCHES: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/models/utah-teapot-newell.patches"
));

/// Bernstein basis of degree 3 and its derivative at t.
fn bernstein(t: f32) -> ([f32; 4], [f32; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t],
        [
            -3.0 * s * s,
            3.0 * s * s - 6.0 * t * s,
            6.0 * t * s - 3.0 * t * t,
            3.0 * t * t,
        ],
    )
}

/// Point and partial derivatives of a bicubic patch (control points row-major, 4 × 4).
fn eval_patch(cp: &[Vec3; 16], u: f32, v: f32) -> (Vec3, Vec3, Vec3) {
    let (bu, du) = bernstein(u);
    let (bv, dv) = bernstein(v);
    let (mut p, mut pu, mut pv) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
    for i in 0..4 {
        for j in 0..4 {
            let c = cp[i * 4 + j];
            p += c * bu[i] * bv[j];
            pu += c * du[i] * bv[j];
            pv += c * bu[i] * dv[j];
        }
    }
    (p, pu, pv)
}

/// The analytic normal ∂p/∂u × ∂p/∂v; at a degenerate point (the lid's and the bottom's
/// centres, where a patch edge collapses) it is taken a little inside the patch.
fn patch_normal(cp: &[Vec3; 16], u: f32, v: f32) -> Vec3 {
    let (_, pu, pv) = eval_patch(cp, u, v);
    let n = pu.cross(pv);
    if n.length_squared() > 1e-12 {
        return n.normalize();
    }
    let (u2, v2) = (u.clamp(1e-3, 1.0 - 1e-3), v.clamp(1e-3, 1.0 - 1e-3));
    let (_, pu, pv) = eval_patch(cp, u2, v2);
    pu.cross(pv).normalize_or(Vec3::Z)
}

/// Parses Newell's patches: `patch N` then 16 lines `x y z`; `#` comments.
fn parse_patches(text: &str) -> Result<Vec<[Vec3; 16]>, String> {
    let mut patches = Vec::new();
    let mut current: Vec<Vec3> = Vec::new();
    let mut started = false;
    for (no, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if line.starts_with("patch") {
            if started {
                patches.push(to_patch(&current, no)?);
            }
            current.clear();
            started = true;
            continue;
        }
        let v: Result<Vec<f32>, _> = line.split_whitespace().map(str::parse::<f32>).collect();
        match v {
            Ok(v) if v.len() == 3 && started => current.push(Vec3::new(v[0], v[1], v[2])),
            _ => {
                return Err(format!(
                    "line {}: expected `patch N` or `x y z`, found `{line}`",
                    no + 1
                ))
            }
        }
    }
    if started {
        patches.push(to_patch(&current, text.lines().count())?);
    }
    if patches.is_empty() {
        return Err("no patches".into());
    }
    Ok(patches)
}

fn to_patch(points: &[Vec3], line: usize) -> Result<[Vec3; 16], String> {
    points.try_into().map_err(|_| {
        format!(
            "patch ending before line {}: {} control points, expected 16",
            line + 1,
            points.len()
        )
    })
}

/// The teapot in Newell's units, `res` × `res` quads per patch, analytic normals oriented
/// outward (away from the teapot's vertical axis, or up/down for the lid and the bottom).
pub(super) fn teapot(res: usize) -> Result<TriangleMesh, String> {
    let res = res.max(1);
    let mut out = TriangleMesh::default();
    for cp in parse_patches(TEAPOT_PATCHES)? {
        let base = out.positions.len() as u32;
        let mut flip_votes = 0i32;
        for i in 0..=res {
            for j in 0..=res {
                let (u, v) = (i as f32 / res as f32, j as f32 / res as f32);
                let (p, _, _) = eval_patch(&cp, u, v);
                let n = patch_normal(&cp, u, v);
                // Outward test against the teapot's rough centre (0, 0, 1.5).
                flip_votes += if n.dot(p - Vec3::new(0.0, 0.0, 1.5)) < 0.0 {
                    1
                } else {
                    -1
                };
                out.positions.push(p);
                out.normals.push(n);
            }
        }
        let flip = flip_votes > 0;
        let first = base as usize;
        if flip {
            out.normals[first..].iter_mut().for_each(|n| *n = -*n);
        }
        let idx = |i: usize, j: usize| base + (i * (res + 1) + j) as u32;
        for i in 0..res {
            for j in 0..res {
                let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
                let quad = if flip { [a, c, b, a, d, c] } else { [a, b, c, a, c, d] };
                out.indices.extend(quad);
            }
        }
    }
    Ok(out)
}
