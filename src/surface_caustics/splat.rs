//! Flux-conserving rasterisation of the cross-sections S′ (§5.1) into a slice's texels.
//!
//! A cross-section carries the flux Φ = A · mean(E_h) of its volume (E_h linear across it,
//! `crate::illumination`'s flux conservation). Rasterised as a triangle it adds E_h to the
//! texels whose centres it covers, which is Φ only on average: near a focus the cross-sections
//! shrink below a texel and each one lands whole on a texel or is lost, so the caustic network
//! the ripples focus is sampled hit-or-miss. Here every cross-section smaller than
//! [`SPLAT_TEXELS`] texel is replaced by a small triangle about the centre of the texel under
//! its centroid, which covers that one texel centre and no other, carrying
//! E = Φ / (texel area): its whole flux lands in one texel, at most ~0.7 texel from where it
//! was. Larger ones keep their shape (their coverage error is a band along the edges, small
//! against their area). Plain GL still: the same triangles, the same additive pass; the
//! replacement is made on the CPU where the cross-sections are built.
use glam::{Vec2, Vec3};

use super::slices::Stack;
use crate::illumination::SlabVertices;

/// Cross-sections below this area, in texels, are splatted into one texel.
const SPLAT_TEXELS: f32 = 1.0;

/// The splat triangle's corners about a texel centre, in texels: inside the texel's square of
/// side 1 (so it covers that centre and no other) and wound counter-clockwise.
const SPLAT_CORNERS: [Vec2; 3] = [Vec2::new(-0.4, -0.4), Vec2::new(0.4, -0.4), Vec2::new(0.0, 0.4)];

/// Texel coordinates in `st`'s images (one tile: `size`² texels over the rectangle) of the
/// image-plane point (u, v).
fn to_texels(st: &Stack, uv: Vec2) -> Vec2 {
    (uv - st.rect_min) / st.rect_size * st.size as f32
}

/// The point at depth `z` whose (u, v) in `st` is `uv`: (x, y, z) with x u_x + z u_z = u and
/// y v_y + z v_z = v (u = (1, 0, u_z), v = (0, 1, v_z) for every stack this is used with).
fn at_depth(st: &Stack, uv: Vec2, z: f32) -> Vec3 {
    Vec3::new((uv.x - z * st.u.z) / st.u.x, (uv.y - z * st.v.z) / st.v.y, z)
}

/// Replaces `v`'s cross-sections (consecutive vertex triples, each on one horizontal plane)
/// smaller than [`SPLAT_TEXELS`] texels of `st`'s images by one-texel splats of the same flux
/// (see the module's docs). Returns how many were replaced.
pub(super) fn splat_small(v: &mut SlabVertices, st: &Stack) -> usize {
    debug_assert!(st.u.y == 0.0 && st.v.x == 0.0, "image axes (1, 0, u_z), (0, 1, v_z)");
    let width = v.band_groups * 4;
    let mut replaced = 0;
    for t in 0..v.count / 3 {
        let p = |i: usize| Vec3::from_slice(&v.positions[3 * (3 * t + i)..3 * (3 * t + i) + 3]);
        let (p0, p1, p2) = (p(0), p(1), p(2));
        let q = [p0, p1, p2].map(|x| to_texels(st, st.uv(x)));
        let area = 0.5 * (q[1] - q[0]).perp_dot(q[2] - q[0]).abs();
        if area >= SPLAT_TEXELS {
            continue;
        }
        replaced += 1;
        // Φ / texel area = mean(E) · A / texel area, with A in texels (the same ratio).
        let scale = area / 3.0;
        let centre = ((q[0] + q[1] + q[2]) / 3.0).floor() + Vec2::splat(0.5);
        let z = (p0.z + p1.z + p2.z) / 3.0;
        let mut e = vec![0.0f32; width];
        let mut e_perp = vec![0.0f32; width];
        let mut dir = Vec3::ZERO;
        for i in 0..3 {
            let k = 3 * t + i;
            for b in 0..width {
                e[b] += v.e_h[k * width + b] * scale;
                e_perp[b] += v.e_perp[k * width + b] * scale;
            }
            let w: f32 = v.e_h[k * width..(k + 1) * width].iter().sum();
            dir += Vec3::from_slice(&v.directions[3 * k..3 * k + 3]) * w.max(1e-30);
        }
        let dir = dir.normalize_or(Vec3::NEG_Z);
        for (i, c) in SPLAT_CORNERS.iter().enumerate() {
            let k = 3 * t + i;
            let uv = st.rect_min + (centre + *c) / st.size as f32 * st.rect_size;
            v.positions[3 * k..3 * k + 3].copy_from_slice(&at_depth(st, uv, z).to_array());
            v.directions[3 * k..3 * k + 3].copy_from_slice(&dir.to_array());
            v.e_h[k * width..(k + 1) * width].copy_from_slice(&e);
            v.e_perp[k * width..(k + 1) * width].copy_from_slice(&e_perp);
        }
    }
    replaced
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An oblique stack (images projected along a slanted direction) over [−0.5, 0.5]², 64²
    /// texels of 1/64 m.
    fn stack() -> Stack {
        Stack {
            u: Vec3::new(1.0, 0.0, 0.3),
            v: Vec3::new(0.0, 1.0, -0.2),
            n: Vec3::NEG_Z,
            proj: Vec3::new(-0.3, 0.2, -1.0).normalize(),
            rect_min: Vec2::splat(-0.5),
            rect_size: Vec2::ONE,
            off0: 0.0,
            step: 0.1,
            count: 1,
            size: 64,
        }
    }

    /// Two cross-sections at depth 0.25: a sliver of 0.3 texel² and a triangle of 50 texels²;
    /// E_h differs per corner and band.
    fn vertices(st: &Stack) -> SlabVertices {
        let z = -0.25;
        let texel = 1.0 / 64.0;
        let tri = |c: Vec2, a: Vec2, b: Vec2| [c, c + a * texel, c + b * texel].map(|uv| at_depth(st, uv, z));
        let small = tri(Vec2::new(0.1037, -0.2211), Vec2::new(1.2, 0.1), Vec2::new(0.3, 0.5));
        let big = tri(Vec2::new(-0.3, 0.2), Vec2::new(10.0, 0.0), Vec2::new(0.0, 10.0));
        let mut v = SlabVertices::empty(2);
        for (i, p) in small.iter().chain(&big).enumerate() {
            v.positions.extend(p.to_array());
            v.directions
                .extend(Vec3::new(0.1 * i as f32, 0.0, -1.0).normalize().to_array());
            v.e_h.extend((0..8).map(|b| 1.0 + (i + b) as f32));
            v.e_perp.extend((0..8).map(|b| 2.0 + (i + b) as f32));
            v.count += 1;
        }
        v
    }

    fn flux(v: &SlabVertices, st: &Stack, t: usize) -> Vec<f32> {
        let q: Vec<Vec2> = (0..3)
            .map(|i| st.uv(Vec3::from_slice(&v.positions[3 * (3 * t + i)..])))
            .collect();
        let area = 0.5 * (q[1] - q[0]).perp_dot(q[2] - q[0]).abs();
        (0..8)
            .map(|b| area * (0..3).map(|i| v.e_h[(3 * t + i) * 8 + b]).sum::<f32>() / 3.0)
            .collect()
    }

    #[test]
    fn a_sub_texel_cross_section_lands_whole_in_the_texel_under_its_centroid() {
        let st = stack();
        let before = vertices(&st);
        let mut after = before.clone();
        assert_eq!(splat_small(&mut after, &st), 1, "only the sliver is splatted");
        // The large one is untouched.
        assert_eq!(before.positions[9..], after.positions[9..]);
        assert_eq!(before.e_h[24..], after.e_h[24..]);
        // The sliver's flux Φ is now E over one texel: E · texel area = Φ, per band.
        let texel_area = (1.0f32 / 64.0).powi(2);
        let phi = flux(&before, &st, 0);
        for (b, &phi) in phi.iter().enumerate() {
            let e = after.e_h[b];
            assert!(
                (0..3).all(|i| after.e_h[i * 8 + b] == e),
                "one value at the three corners"
            );
            assert!(
                (e * texel_area / phi - 1.0).abs() < 1e-4,
                "band {b}: {} vs {}",
                e * texel_area,
                phi
            );
        }
        // Its corners cover the centre of the texel under the old centroid and no other.
        let texels = |v: &SlabVertices| -> Vec<Vec2> {
            (0..3)
                .map(|i| to_texels(&st, st.uv(Vec3::from_slice(&v.positions[3 * i..]))))
                .collect()
        };
        let (old, new) = (texels(&before), texels(&after));
        let centre = ((old[0] + old[1] + old[2]) / 3.0).floor() + Vec2::splat(0.5);
        for q in &new {
            assert!(
                (*q - centre).abs().max_element() < 0.5,
                "corner {q} near texel centre {centre}"
            );
        }
        let inside = |p: Vec2| {
            let s = |a: Vec2, b: Vec2| (b - a).perp_dot(p - a);
            let (a, b, c) = (s(new[0], new[1]), s(new[1], new[2]), s(new[2], new[0]));
            (a >= 0.0 && b >= 0.0 && c >= 0.0) || (a <= 0.0 && b <= 0.0 && c <= 0.0)
        };
        assert!(inside(centre), "the splat covers its texel's centre");
        // Still on the same plane.
        for i in 0..3 {
            assert!((after.positions[3 * i + 2] + 0.25).abs() < 1e-6);
        }
    }
}
