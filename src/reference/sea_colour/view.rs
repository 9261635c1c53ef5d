//! The view ray in the water: the exact single-scattering integral, the floor, the nodes
//! where J2 is evaluated and the integral of J2 between them.
use glam::Vec3;

/// ∫_a^b e^{−k s} ds (k may be 0 or negative).
pub(crate) fn int_exp(k: f32, a: f32, b: f32) -> f32 {
    if b <= a {
        return 0.0;
    }
    let (k, a, b) = (f64::from(k), f64::from(a), f64::from(b));
    let r = if (k * (b - a)).abs() < 1e-6 {
        (-k * a).exp() * (b - a) * (1.0 - 0.5 * k * (b - a))
    } else {
        (-k * a).exp() * -(-k * (b - a)).exp_m1() / k
    };
    r as f32
}

/// The refracted view ray: from `origin` (the surface point P_s) along `dir` (t, unit, down)
/// to `end` (the floor at `floor`, or the deep-water cutoff).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewRay {
    /// P_s on the surface, metres.
    pub origin: Vec3,
    /// The unit refracted direction t (down).
    pub dir: Vec3,
    /// Length of the ray in the water, metres.
    pub end: f32,
    /// Distance to the floor, metres, None in deep water.
    pub floor: Option<f32>,
}

impl ViewRay {
    /// μ_v = −t.z.
    pub(crate) fn mu(&self) -> f32 {
        -self.dir.z
    }

    /// Where depth max(0, −z) starts to grow (0 when P_s is at or under z = 0).
    pub(crate) fn s_under(&self) -> f32 {
        (self.origin.z / self.mu()).clamp(0.0, self.end)
    }

    /// The point at `s`, with z clamped to the mean surface (depth max(0, −z)).
    pub(crate) fn point(&self, s: f32) -> Vec3 {
        let p = self.origin + self.dir * s;
        Vec3::new(p.x, p.y, p.z.min(0.0))
    }

    /// ∫_0^end e^{−c s} exp(−c depth(s)/μ) ds, exact (depth piecewise linear in s).
    pub(crate) fn beam_integral(&self, c: f32, mu: f32) -> f32 {
        let s0 = self.s_under();
        // On [s0, end]: depth = d0 + μ_v (s − s0), d0 the depth of P_s under z = 0 (0 over a
        // crest): a trough's beams start at the trough's own depth.
        let d0 = (-self.origin.z).max(0.0);
        let k = c * (1.0 + self.mu() / mu);
        int_exp(c, 0.0, s0) + (-c * s0 - c * d0 / mu).exp() * int_exp(k, 0.0, self.end - s0)
    }

    /// The nodes s where J2 is evaluated: 0, the point s0 where the ray goes under z = 0, then
    /// steps of `step`/16, /8, /4, /2 (J2 grows like z ln z just under the surface, where the
    /// light scattered down from near-horizontal directions builds up), then from `step` on
    /// steps growing by `GROWTH` each, and `end`.
    pub(crate) fn nodes(&self, step: f32) -> Vec<f32> {
        let mut s = vec![0.0];
        let s0 = self.s_under();
        if s0 > 0.0 {
            s.push(s0);
        }
        let mut h = step / 16.0;
        let mut x = s0 + h;
        while x < self.end - 0.25 * h {
            s.push(x);
            h *= if h < step { 2.0 } else { GROWTH };
            x += h;
        }
        if self.end > *s.last().unwrap_or(&0.0) {
            s.push(self.end);
        }
        s
    }
}

/// Growth of the J2 node spacing along the view ray.
pub(crate) const GROWTH: f32 = 1.2;

/// Sub-segments per node interval when J is refined by [`refine`].
pub(crate) const REFINE: usize = 8;

/// ∫ J(s) e^{−c s} ds over the nodes, J interpolated log-linearly between them (linearly
/// where a value is ≤ 0), each segment integrated exactly.
pub(crate) fn integrate_nodes(s: &[f32], j: &[f32], c: f32) -> f32 {
    let mut total = 0.0;
    for k in 0..s.len().saturating_sub(1) {
        let (a, b, ja, jb) = (s[k], s[k + 1], j[k], j[k + 1]);
        let h = b - a;
        if h <= 0.0 {
            continue;
        }
        if ja > 0.0 && jb > 0.0 {
            let alpha = (ja / jb).ln() / h; // J = ja e^{−α (s − a)}
            total += ja * (-c * a).exp() * int_exp(alpha + c, 0.0, h);
        } else {
            // J = ja + (jb − ja)(s − a)/h: ∫ e^{−c s} and ∫ (s − a) e^{−c s}.
            let i0 = int_exp(c, 0.0, h);
            let i1 = if c * h < 1e-4 {
                0.5 * h * h
            } else {
                (i0 - h * (-c * h).exp()) / c
            };
            total += (-c * a).exp() * (ja * i0 + (jb - ja) / h * i1);
        }
    }
    total
}

/// Quadratic through (x_i, y_i), i = 0..3, at x.
fn quadratic(x: [f32; 3], y: [f32; 3], at: f32) -> f32 {
    let l = |i: usize, k: usize, m: usize| (at - x[k]) * (at - x[m]) / ((x[i] - x[k]) * (x[i] - x[m]));
    y[0] * l(0, 1, 2) + y[1] * l(1, 0, 2) + y[2] * l(2, 0, 1)
}

/// Refines nodes (s, J) to `REFINE` sub-segments per interval, ln J interpolated by the mean of
/// the quadratics through the interval's neighbours on each side (one side at the ends), not
/// across `break_at` (where the ray goes under z = 0 and J has a kink). With a value ≤ 0 in
/// reach the interval is kept as it is (then [`integrate_nodes`] interpolates linearly).
pub(crate) fn refine(s: &[f32], j: &[f32], break_at: f32) -> (Vec<f32>, Vec<f32>) {
    let n = s.len();
    let (mut rs, mut rj) = (vec![s[0]], vec![j[0]]);
    let ln: Vec<f32> = j.iter().map(|v| if *v > 0.0 { v.ln() } else { f32::NAN }).collect();
    let usable = |i: usize, k: usize| {
        let (lo, hi) = (i.min(k), i.max(k));
        let crosses = s[lo] < break_at && s[hi] > break_at;
        !crosses && (lo..=hi).all(|q| ln[q].is_finite())
    };
    for k in 0..n.saturating_sub(1) {
        let mut fits: Vec<[usize; 3]> = Vec::new();
        if k >= 1 && usable(k - 1, k + 1) {
            fits.push([k - 1, k, k + 1]);
        }
        if k + 2 < n && usable(k, k + 2) {
            fits.push([k, k + 1, k + 2]);
        }
        if !fits.is_empty() && usable(k, k + 1) {
            for m in 1..REFINE {
                let x = s[k] + (s[k + 1] - s[k]) * m as f32 / REFINE as f32;
                let l: f32 = fits
                    .iter()
                    .map(|f| quadratic([s[f[0]], s[f[1]], s[f[2]]], [ln[f[0]], ln[f[1]], ln[f[2]]], x))
                    .sum::<f32>()
                    / fits.len() as f32;
                rs.push(x);
                rj.push(l.exp());
            }
        }
        rs.push(s[k + 1]);
        rj.push(j[k + 1]);
    }
    (rs, rj)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_segments() {
        assert!((int_exp(0.0, 1.0, 3.0) - 2.0).abs() < 1e-6);
        let e = ((-0.5f64).exp() - (-1.5f64).exp()) / 0.5;
        assert!((int_exp(0.5, 1.0, 3.0) as f64 - e).abs() < 1e-6);
        // Exponential J is integrated exactly whatever the nodes.
        let s = [0.0f32, 0.3, 1.0, 2.5, 7.0];
        let j: Vec<f32> = s.iter().map(|x| 2.0 * (-0.4 * x).exp()).collect();
        let exact = 2.0 * (1.0 - (-1.1f32 * 7.0).exp()) / 1.1;
        assert!((integrate_nodes(&s, &j, 0.7) - exact).abs() < 1e-5 * exact);
        // A linear J with a zero end uses the linear rule: ∫_0^2 (2 − s) e^{−s} ds.
        let got = integrate_nodes(&[0.0, 2.0], &[2.0, 0.0], 1.0);
        let exact = 1.0 + (-2.0f32).exp();
        assert!((got - exact).abs() < 1e-5, "{got} vs {exact}");
    }

    #[test]
    fn refinement_reproduces_log_quadratics() {
        let s = [0.0f32, 0.25, 0.55, 0.91, 1.34, 1.86, 2.5];
        let f = |x: f32| (1.0 - 0.8 * x + 0.3 * x * x).exp();
        let j: Vec<f32> = s.iter().map(|&x| f(x)).collect();
        let (rs, rj) = refine(&s, &j, 0.0);
        assert_eq!(rs.len(), (s.len() - 1) * REFINE + 1);
        for (x, v) in rs.iter().zip(&rj) {
            assert!((v - f(*x)).abs() < 1e-5 * f(*x), "{x}: {v} vs {}", f(*x));
        }
        // Not across the break, nor through values ≤ 0.
        let (rs, _) = refine(&[0.0, 0.1, 0.5, 1.0], &[1.0, 1.0, 0.8, 0.7], 0.1);
        assert_eq!(rs.len(), 1 + 1 + 2 * REFINE);
        let (rs, _) = refine(&[0.0, 0.1, 0.5], &[0.0, 1.0, 0.8], 0.0);
        assert_eq!(rs.len(), 3);
    }

    #[test]
    fn nodes_cover_the_ray() {
        let r = ViewRay {
            origin: Vec3::new(0.0, 0.0, 0.1),
            dir: Vec3::new(0.6, 0.0, -0.8),
            end: 20.0,
            floor: None,
        };
        let n = r.nodes(0.25);
        assert_eq!(n[0], 0.0);
        assert!(
            (n[1] - 0.125).abs() < 1e-6 && (n[2] - 0.125 - 0.25 / 16.0).abs() < 1e-6,
            "{n:?}"
        );
        assert_eq!(*n.last().unwrap(), 20.0);
        assert!(n.windows(2).all(|w| w[1] > w[0]));
        // Above z = 0 the beams are unattenuated by depth.
        let i = r.beam_integral(0.2, 0.9);
        let k = 0.2 * (1.0 + 0.8 / 0.9);
        let exact = int_exp(0.2, 0.0, 0.125) + (-0.2f32 * 0.125).exp() * (1.0 - (-k * 19.875f32).exp()) / k;
        assert!((i - exact).abs() < 1e-6);
    }
}
