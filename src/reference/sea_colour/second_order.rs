//! The second-order source J2(P) = ∫₄π β(ω·v) L1(P, ω) dω (v = −t, toward the eye) by a
//! deterministic multiple-importance quadrature over the sphere, independent of the GPU
//! method's (θ, φ) grid about the sun.
//!
//! For one beam j the integrand is f_j(ω) = β(ω·v) β(ω_j·ω) E_j K_j(P, ω) with
//! K_j = `model::l1_path_integral` (exact along the backward path). β is sharply
//! forward-peaked, so f_j has two narrow peaks: at ω = ω_j (the first scattering is nearly
//! forward) and at ω = v (the second one is). The quadrature combines *strategies*, each N
//! deterministic directions (a Fibonacci lattice: u₁ = (k + ½)/N, azimuth 2π frac(k/φ)) drawn
//! from a density over the sphere:
//! * for every *peaked* scattering component i of the water (mean cosine > 0.2, e.g. Petzold,
//!   Henyey–Greenstein with large g): the component's phase function p_i about ω_j (cos θ by
//!   its inverse CDF, `PhaseFunction::sample_cos`), and the same about v;
//! * one uniform strategy 1/4π (which carries the nearly isotropic components, e.g. molecular
//!   scattering, and the smooth parts of K).
//!
//! and weights each direction by the multi-sample balance heuristic (Veach 1997, §9.2):
//!     J2 ≈ Σ_strategies Σ_k f(ω_k) / D(ω_k),   D(ω) = Σ_s N_s p_s(ω).
//! This is an unbiased estimator for any allocation, and here, with stratified directions, a
//! quadrature whose weights f/D stay bounded across both peaks, with no partition of the sphere
//! and no double counting. The sun's beam uses N = `second_order_samples` per strategy; each
//! sky beam (weak, 1/128 of the sky each by default) uses N/8 (at least 16).
//!
//! The phase-function *shapes* of the components are the same in every band (only their b_i
//! change), so directions, densities and the component values are shared by the bands.
use glam::Vec3;

use crate::optics::phase::PhaseFunction;
use crate::sea_colour::model::{backward_length, l1_path_integral, Bathymetry, WaterLight};

/// Most scattering components of a water model (Jerlov: molecular + particles).
pub(crate) const MAX_COMPONENTS: usize = 4;

/// A component is sampled about both peaks when its mean cosine exceeds this.
const PEAKED_MEAN_COSINE: f32 = 0.2;

/// The water's scattering by band: the component shapes and b_i per band.
#[derive(Clone, Debug)]
pub(crate) struct Scattering {
    pub(crate) shapes: Vec<PhaseFunction>,
    /// `b[band][component]`, m⁻¹.
    pub(crate) b: Vec<Vec<f32>>,
}

impl Scattering {
    /// β of band `band` from the component values `p` (sr⁻¹) at one angle.
    pub(crate) fn vsf(&self, band: usize, p: &[f32; MAX_COMPONENTS]) -> f32 {
        self.b[band].iter().zip(p).map(|(b, p)| b * p).sum()
    }

    /// The component values at cos ψ.
    pub(crate) fn eval(&self, cos: f32) -> [f32; MAX_COMPONENTS] {
        let mut p = [0.0; MAX_COMPONENTS];
        for (o, s) in p.iter_mut().zip(&self.shapes) {
            *o = s.eval(cos);
        }
        p
    }
}

/// One direction of the quadrature for a (beam, view) pair.
pub(crate) struct Node {
    pub(crate) dir: Vec3,
    /// Component values at ω·ω_j and at ω·v.
    pub(crate) p_beam: [f32; MAX_COMPONENTS],
    pub(crate) p_view: [f32; MAX_COMPONENTS],
    /// 1 / D(ω).
    pub(crate) weight: f32,
}

/// Local lattice of one strategy: (cos θ, sin θ, cos φ, sin φ) about its axis.
type Lattice = Vec<[f32; 4]>;

/// The strategies' lattices for the sun's sample count and the sky beams'.
pub(crate) struct Quadrature {
    peaked: Vec<usize>,
    sun: (Vec<Lattice>, Lattice),
    sky: (Vec<Lattice>, Lattice),
}

fn lattice(n: usize, cos_of: impl Fn(f32) -> f32) -> Lattice {
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    (0..n)
        .map(|k| {
            let u1 = (k as f32 + 0.5) / n as f32;
            let c = cos_of(u1).clamp(-1.0, 1.0);
            let s = (1.0 - c * c).max(0.0).sqrt();
            let phi = std::f64::consts::TAU * (k as f64 * golden).fract();
            [c, s, phi.cos() as f32, phi.sin() as f32]
        })
        .collect()
}

/// An orthonormal frame (t1, t2) perpendicular to the unit `a`.
fn frame(a: Vec3) -> (Vec3, Vec3) {
    let helper = if a.x.abs() < 0.7 { Vec3::X } else { Vec3::Y };
    let t1 = a.cross(helper).normalize();
    (t1, a.cross(t1))
}

impl Quadrature {
    /// `n` directions per strategy for the sun, n/8 (≥ 16) for sky beams.
    pub(crate) fn new(scattering: &Scattering, n: usize) -> Quadrature {
        let peaked: Vec<usize> = (0..scattering.shapes.len())
            .filter(|&i| scattering.shapes[i].mean_cosine() > PEAKED_MEAN_COSINE)
            .collect();
        let build = |n: usize| {
            let n = n.max(1);
            let lat = peaked
                .iter()
                .map(|&i| lattice(n, |u| scattering.shapes[i].sample_cos(u)))
                .collect();
            (lat, lattice(n, |u| 1.0 - 2.0 * u))
        };
        Quadrature {
            sun: build(n),
            sky: build((n / 8).max(16)),
            peaked,
        }
    }

    /// Visits every direction of the quadrature for beam direction `wj` and view direction `v`
    /// (both unit), with `sun` choosing the sample count.
    pub(crate) fn visit(&self, sc: &Scattering, wj: Vec3, v: Vec3, sun: bool, mut f: impl FnMut(&Node)) {
        let (peak_lats, uniform) = if sun { &self.sun } else { &self.sky };
        let n = uniform.len() as f32;
        debug_assert!(peak_lats.iter().all(|l| l.len() == uniform.len()));
        let frames = [(wj, frame(wj)), (v, frame(v))];
        let density = |p_beam: &[f32; MAX_COMPONENTS], p_view: &[f32; MAX_COMPONENTS]| {
            let peaks: f32 = self.peaked.iter().map(|&i| p_beam[i] + p_view[i]).sum();
            n * (peaks + 1.0 / (4.0 * std::f32::consts::PI))
        };
        for (lat, &comp) in peak_lats.iter().zip(&self.peaked) {
            for (about_view, &(axis, (t1, t2))) in frames.iter().enumerate() {
                for &[c, s, cp, sp] in lat {
                    let dir = (axis * c + (t1 * cp + t2 * sp) * s).normalize();
                    // The sampled cosine is exact about its own axis (f32 dot products near 1
                    // would lose the forward cone); the other cosine is a dot product.
                    let (cj, cv) = if about_view == 1 {
                        (dir.dot(wj), c)
                    } else {
                        (c, dir.dot(v))
                    };
                    let mut node = Node {
                        dir,
                        p_beam: sc.eval(cj),
                        p_view: sc.eval(cv),
                        weight: 0.0,
                    };
                    debug_assert!(node.p_beam[comp] >= 0.0);
                    node.weight = 1.0 / density(&node.p_beam, &node.p_view);
                    f(&node);
                }
            }
        }
        for &[c, s, cp, sp] in uniform {
            let dir = Vec3::new(s * cp, s * sp, c);
            let mut node = Node {
                dir,
                p_beam: sc.eval(dir.dot(wj)),
                p_view: sc.eval(dir.dot(v)),
                weight: 0.0,
            };
            node.weight = 1.0 / density(&node.p_beam, &node.p_view);
            f(&node);
        }
    }
}

/// J2 at the points `points` (in the water, z ≤ 0) of one view ray (direction toward the eye
/// `v`), for every band: `out[k * bands + b]` (W m⁻³ sr⁻¹ nm⁻¹), accumulated.
#[allow(clippy::too_many_arguments)]
pub(crate) fn j2_at(
    quad: &Quadrature,
    sc: &Scattering,
    c: &[f32],
    beams: &[WaterLight],
    bathy: &Bathymetry,
    v: Vec3,
    points: &[Vec3],
    out: &mut [f32],
) {
    let nb = c.len();
    let mut w = vec![0f32; nb];
    let depths: Vec<f32> = points.iter().map(|p| (-p.z).max(0.0)).collect();
    let mut head = vec![0f32; points.len() * nb];
    for beam in beams {
        // The beam's attenuation to each point, e^{−c z/μ_j}, is common to all directions:
        // K_j = head · l1_path_integral(c, 0, μ_j, w, L).
        for (k, z) in depths.iter().enumerate() {
            for b in 0..nb {
                head[k * nb + b] = (-c[b] * z / beam.mu).exp();
            }
        }
        quad.visit(sc, beam.dir, v, beam.is_sun, |node| {
            let mut any = false;
            for (b, wb) in w.iter_mut().enumerate() {
                *wb = sc.vsf(b, &node.p_view) * sc.vsf(b, &node.p_beam) * beam.e[b] * node.weight;
                any |= *wb > 0.0;
            }
            if !any {
                return;
            }
            for (k, p) in points.iter().enumerate() {
                let len = backward_length(bathy, *p, -node.dir);
                if len <= 0.0 {
                    continue;
                }
                for b in 0..nb {
                    let kj = l1_path_integral(c[b], 0.0, beam.mu, node.dir.z, len);
                    if kj.is_finite() {
                        out[k * nb + b] += w[b] * head[k * nb + b] * kj;
                    }
                }
            }
        });
    }
}
