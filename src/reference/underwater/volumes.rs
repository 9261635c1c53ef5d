//! The shafts of the §4 reference (the parent module's docs): which illumination volumes hold a
//! point and their exact E_⊥ there, and each viewing ray's exact chords through them.
use glam::{Vec2, Vec3};

use super::bvh::Bvh;
use crate::illumination::{clamp_area, signed_area_xy, IlluminationVolumes};
use crate::surface::SurfaceMesh;
use crate::water_light::BandOptics;

/// The containment test: which illumination volumes hold a point, and their E_⊥ there.
pub(super) struct VolumeFinder<'a> {
    vols: &'a IlluminationVolumes,
    mesh: &'a SurfaceMesh,
    mean: Vec3,
    radius: i64,
    deepest: f32,
    c: Vec<f32>,
}

impl<'a> VolumeFinder<'a> {
    pub(super) fn new(vols: &'a IlluminationVolumes, mesh: &'a SurfaceMesh, c: Vec<f32>) -> VolumeFinder<'a> {
        let nv = mesh.positions.len();
        let mean = ((0..nv).map(|v| vols.ray_direction(v)).sum::<Vec3>()).normalize_or(Vec3::NEG_Z);
        let deepest = vols.planes().last().copied().unwrap_or(0.0);
        // The largest horizontal drift of a vertex ray from the mean ray at the deepest plane.
        let drift = (0..nv)
            .map(|v| {
                let p = mesh.positions[v];
                let (r, l) = (vols.ray_direction(v), (-deepest - p.z));
                ((r / -r.z - mean / -mean.z) * l).truncate().length()
            })
            .fold(0.0f32, f32::max);
        let cell = mesh.cell_size().min_element();
        VolumeFinder {
            vols,
            mesh,
            mean,
            radius: (drift / cell).ceil() as i64 + 1,
            deepest,
            c,
        }
    }

    /// Every volume containing `x`: `f(E_⊥ per band, interpolated ray direction)`.
    pub(super) fn volumes_at(&self, x: Vec3, e: &mut [f32], mut f: impl FnMut(&[f32], Vec3)) {
        let depth = -x.z;
        if depth <= 0.0 || depth > self.deepest {
            return;
        }
        let m = self.mesh;
        let x0 = x.truncate() - (self.mean / -self.mean.z).truncate() * depth;
        let cs = m.cell_size();
        let ci = ((x0 - m.min) / cs).floor();
        let (ci, cj) = (ci.x as i64, ci.y as i64);
        for j in (cj - self.radius).max(0)..=(cj + self.radius).min(m.cells_y as i64 - 1) {
            for i in (ci - self.radius).max(0)..=(ci + self.radius).min(m.cells_x as i64 - 1) {
                for t in [
                    2 * (j as usize * m.cells_x + i as usize),
                    2 * (j as usize * m.cells_x + i as usize) + 1,
                ] {
                    e.iter_mut().for_each(|v| *v = 0.0);
                    if let Some(r) = self.add_volume(t, x, depth, e) {
                        f(e, r.normalize_or(self.mean));
                    }
                }
            }
        }
    }

    fn add_volume(&self, t: usize, x: Vec3, depth: f32, e: &mut [f32]) -> Option<Vec3> {
        let v = self.vols.volume_triangle(t).map(|i| i as usize);
        let (r, p): (Vec<Vec3>, Vec<Vec3>) = v
            .iter()
            .map(|&i| {
                let (p0, r) = (self.vols.level_position(i, 0), self.vols.ray_direction(i));
                (r, p0 + r * ((-depth - p0.z) / r.z))
            })
            .unzip();
        let a = signed_area_xy(p[0], p[1], p[2]);
        if a == 0.0 || !a.is_finite() {
            return None;
        }
        let lam = [(1, 2), (2, 0), (0, 1)].map(|(j, k)| signed_area_xy(x, p[j], p[k]) / a);
        if lam.iter().any(|&l| l < 0.0) {
            return None;
        }
        let area = clamp_area(a, self.vols.signed_area(t, 0));
        for (b, eb) in e.iter_mut().enumerate() {
            let flux = self.vols.flux(t, b);
            for c in 0..3 {
                // E_⊥ = Φ T_v e^{−c l_v} / A_h / |r_v.z| (illumination module docs).
                let l = ((-depth - self.vols.level_position(v[c], 0).z) / r[c].z).max(0.0);
                let tr = self.vols.transmittance(v[c], b);
                *eb += lam[c] * flux * tr * (-self.c[b] * l).exp() / area / r[c].z.abs();
            }
        }
        Some(lam[0] * r[0] + lam[1] * r[1] + lam[2] * r[2])
    }
}

impl VolumeFinder<'_> {
    /// Adds the shafts' radiance along the ray o + s d, s ∈ [0, t_max], to `px` (per band):
    /// Σ over the volumes the ray crosses of ∫ β(α) E_⊥ V e^{−c s} ds on the exact chords (module
    /// docs), with panels of length ≤ `step` / 2.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn shafts(
        &self,
        o: Vec3,
        d: Vec3,
        t_max: f32,
        step: f32,
        objects: &Bvh,
        bands: &[BandOptics],
        px: &mut [f32],
    ) {
        // Lit: 0 < depth(s) = −(o.z + d.z s) ≤ deepest.
        let (lo, hi) = if d.z.abs() < 1e-9 {
            if -o.z > 0.0 && -o.z <= self.deepest {
                (0.0, t_max)
            } else {
                return;
            }
        } else {
            let (s_top, s_deep) = (-o.z / d.z, (-self.deepest - o.z) / d.z);
            (s_top.min(s_deep).max(0.0), s_top.max(s_deep).min(t_max))
        };
        if hi <= lo || hi.is_nan() || lo.is_nan() {
            return;
        }
        let m = self.mesh;
        let cs = m.cell_size();
        let slope = (self.mean / -self.mean.z).truncate();
        // The ray's trace on the surface grid along the mean ray, in cell units.
        let trace = |s: f32| {
            let x = o + d * s;
            (x.truncate() - slope * -x.z - m.min) / cs
        };
        let (a, b) = (trace(lo), trace(hi));
        let r = self.radius as f32 + 1.0;
        let (i0, i1) = (
            ((a.x.min(b.x) - r).floor() as i64).max(0),
            ((a.x.max(b.x) + r).ceil() as i64).min(m.cells_x as i64 - 1),
        );
        let (j0, j1) = (
            ((a.y.min(b.y) - r).floor() as i64).max(0),
            ((a.y.max(b.y) + r).ceil() as i64).min(m.cells_y as i64 - 1),
        );
        let ab = b - a;
        let len2 = ab.length_squared();
        for j in j0..=j1 {
            for i in i0..=i1 {
                let c = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let f = if len2 > 0.0 {
                    ((c - a).dot(ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                if (a + ab * f - c).length() > r + 1.0 {
                    continue;
                }
                let cell = j as usize * m.cells_x + i as usize;
                for t in [2 * cell, 2 * cell + 1] {
                    self.chord_integral(t, o, d, (lo, hi), step, objects, bands, px);
                }
            }
        }
    }

    /// The shafts' radiance from volume `t` along the ray's chords in it within `range`.
    #[allow(clippy::too_many_arguments)]
    fn chord_integral(
        &self,
        t: usize,
        o: Vec3,
        d: Vec3,
        range: (f32, f32),
        step: f32,
        objects: &Bvh,
        bands: &[BandOptics],
        px: &mut [f32],
    ) {
        let nb = bands.len();
        if (0..nb).all(|b| self.vols.flux(t, b) <= 0.0) {
            return;
        }
        let v = self.vols.volume_triangle(t).map(|i| i as usize);
        // Corner c at the ray's depth: p0 + r (δ(s) + p0.z) / −r.z with δ(s) = −(o.z + d.z s);
        // relative to x(s): u_c + w_c s (xy), in f64 (the quadratics' roots).
        let (mut u, mut w) = ([[0.0f64; 2]; 3], [[0.0f64; 2]; 3]);
        for c in 0..3 {
            let (p0, r) = (self.vols.level_position(v[c], 0), self.vols.ray_direction(v[c]));
            let k = -r / r.z; // d(corner)/d(depth), xy
                              // corner(s) = p0.xy + k.xy (δ(s) + p0.z) = p0.xy + k.xy (p0.z − o.z) − k.xy d.z s.
            let base = p0.truncate() + k.truncate() * (p0.z - o.z) - o.truncate();
            let rate = -k.truncate() * d.z - d.truncate();
            u[c] = [base.x as f64, base.y as f64];
            w[c] = [rate.x as f64, rate.y as f64];
        }
        let cross = |p: [f64; 2], q: [f64; 2]| p[0] * q[1] - p[1] * q[0];
        // N_c(s) = ½ q_j × q_k, q = u + w s: coefficients (constant, linear, quadratic).
        let quad: [[f64; 3]; 3] = [(1, 2), (2, 0), (0, 1)].map(|(j, k)| {
            [
                0.5 * cross(u[j], u[k]),
                0.5 * (cross(u[j], w[k]) + cross(w[j], u[k])),
                0.5 * cross(w[j], w[k]),
            ]
        });
        let eval = |q: &[f64; 3], s: f64| q[0] + s * (q[1] + s * q[2]);
        let (lo, hi) = (range.0 as f64, range.1 as f64);
        let mut cuts = vec![lo, hi];
        for q in &quad {
            for root in quadratic_roots(q[2], q[1], q[0]) {
                if root > lo && root < hi {
                    cuts.push(root);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let inside = |s: f64| {
            let n = quad.map(|q| eval(&q, s));
            n.iter().all(|&x| x >= 0.0) || n.iter().all(|&x| x <= 0.0)
        };
        let top = self.vols.signed_area(t, 0);
        let a_min = clamp_area(0.0, top) as f64;
        let area = |s: f64| quad.iter().map(|q| eval(q, s)).sum::<f64>();
        let rz = v.map(|i| self.vols.ray_direction(i).z.abs());
        let dirs = v.map(|i| self.vols.ray_direction(i));
        let p0z = v.map(|i| self.vols.level_position(i, 0).z);
        for span in cuts.windows(2) {
            let (s0, s1) = (span[0], span[1]);
            if s1 - s0 <= 0.0 || !inside(0.5 * (s0 + s1)) {
                continue;
            }
            let panels = ((s1 - s0) / (0.5 * step as f64)).ceil().max(1.0) as usize;
            let h = (s1 - s0) / panels as f64;
            for k in 0..panels {
                let (pa, pb) = (s0 + k as f64 * h, s0 + (k + 1) as f64 * h);
                let sm = 0.5 * (pa + pb);
                // ∫ ds / max(|A|, A_min) over the panel, A linear between its ends.
                let inv_area = h * integral_inv_clamped_linear(area(pa), area(pb), a_min);
                let a_mid = area(sm);
                if a_mid == 0.0 || !a_mid.is_finite() {
                    continue;
                }
                let lam = quad.map(|q| (eval(&q, sm) / a_mid).clamp(0.0, 1.0) as f32);
                let x = o + d * sm as f32;
                let dir = (lam[0] * dirs[0] + lam[1] * dirs[1] + lam[2] * dirs[2]).normalize_or(self.mean);
                if objects.intersect(x, -dir, 1e-4, -x.z / -dir.z).is_some() {
                    continue;
                }
                let cos_a = dir.dot(-d);
                let depth = -x.z;
                for (b, pxb) in px.iter_mut().enumerate() {
                    let flux = self.vols.flux(t, b);
                    let mut e = 0.0;
                    for c in 0..3 {
                        let l = ((-depth - p0z[c]) / dirs[c].z).max(0.0);
                        let tr = self.vols.transmittance(v[c], b);
                        e += lam[c] * flux * tr * (-self.c[b] * l).exp() / rz[c];
                    }
                    let band = &bands[b];
                    *pxb += band.iop.vsf(cos_a) * e * inv_area as f32 * (-band.c * sm as f32).exp();
                }
            }
        }
    }
}

/// Real roots of a x² + b x + c (a, b or both may vanish).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return Vec::new();
    }
    if a.abs() <= 1e-12 * scale {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    // The stable form: q = −(b + sign(b) √disc)/2, roots q/a and c/q.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut r = vec![q / a];
    if q != 0.0 {
        r.push(c / q);
    }
    r
}

/// ∫₀¹ du / max(|a(u)|, m) for a(u) = a0 + (a1 − a0) u, exactly.
fn integral_inv_clamped_linear(a0: f64, a1: f64, m: f64) -> f64 {
    let da = a1 - a0;
    let mut cuts = [0.0, 1.0, 0.0, 0.0, 0.0];
    let mut n = 2;
    if da != 0.0 {
        for v in [-m, 0.0, m] {
            let u = (v - a0) / da;
            if u > 0.0 && u < 1.0 {
                cuts[n] = u;
                n += 1;
            }
        }
    }
    let cuts = &mut cuts[..n];
    cuts.sort_by(f64::total_cmp);
    let a = |u: f64| a0 + da * u;
    let mut sum = 0.0;
    for w in cuts.windows(2) {
        let (u0, u1) = (w[0], w[1]);
        let len = u1 - u0;
        if len <= 0.0 {
            continue;
        }
        let (b0, b1) = (a(u0).abs(), a(u1).abs());
        if a(0.5 * (u0 + u1)).abs() < m {
            sum += len / m;
        } else if (b1 - b0).abs() <= 1e-9 * b0.max(b1) {
            sum += len / b0.max(m);
        } else {
            // |a| is linear from b0 to b1 on the piece (no sign change inside).
            sum += len * (b1 / b0).ln() / (b1 - b0);
        }
    }
    sum
}
