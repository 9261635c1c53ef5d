//! Scattering phase functions p(ψ) (sr⁻¹, ∫₄π p dΩ = 1) of sea water and its particles, with
//! inverse-CDF sampling of cos ψ for Monte Carlo and their mean cosines.
//!
//! Sampling convention: `sample_cos(u)` returns the cosine whose scattering angle has
//! P(angle ≤ ψ(u)) = u, so u = 0 gives forward scattering (cos = 1) and the result falls with u.
//!
//! Forward peak: Petzold's table starts at 0.1° and the Fournier–Forand function diverges at 0°.
//! Inside the cone ψ < 0.1° both are replaced by a function *linear in cos ψ*, continuous at 0.1°
//! and holding exactly the scattered fraction of the original there (for Petzold: the report's
//! cumulative integral at 0.1°, which comes from its log-log extrapolation; for FF: its analytic
//! CDF). This keeps `eval` finite and resolvable with an f32 cosine (the cone is ~25 f32 ulps).

use std::f64::consts::PI;
use std::sync::OnceLock;

use super::data;

#[path = "phase_ff.rs"]
mod ff;
use ff::Ff;

/// Half-angle (radians) of the forward cone modelled linearly in cos ψ (see the module doc).
const CONE_RAD: f64 = 0.1 * PI / 180.0;

/// Morel (1974), in Jerlov & Steemann Nielsen (eds.), Optical Aspects of Oceanography, p. 1–24:
/// molecular phase function of sea water β̃_w(ψ) = 0.06225 (1 + 0.835 cos²ψ) sr⁻¹.
const MOREL_P0: f64 = 0.06225;
const MOREL_K: f64 = 0.835;

/// One of Petzold's (1972) measured volume scattering functions, used normalised to 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PetzoldStation {
    /// AUTEC 7, Tongue of the Ocean, Bahamas (b = 0.117 m⁻¹ at 530 nm). Chosen over AUTEC 8/9
    /// because its b is close to Jerlov IB's (≈ 0.125 m⁻¹ at 530 nm) and pure-water scattering
    /// is only ~2 % of it.
    ClearOcean,
    /// HAOCE 11, Catalina Channel offshore southern California (b = 0.219 m⁻¹).
    Coastal,
    /// NUC 2040, San Diego Harbor (b = 1.824 m⁻¹), the most turbid of the three NUC stations.
    TurbidHarbour,
}

impl PetzoldStation {
    /// Station name as in Petzold (1972) and `assets/optics/petzold1972_vsf.csv`.
    pub fn station_name(self) -> &'static str {
        match self {
            PetzoldStation::ClearOcean => "AUTEC 7",
            PetzoldStation::Coastal => "HAOCE 11",
            PetzoldStation::TurbidHarbour => "NUC 2040",
        }
    }
}

/// A normalised scattering phase function.
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseFunction {
    /// 1/(4π).
    Isotropic,
    /// Henyey & Greenstein (1941), Astrophys. J. 93, 70.
    HenyeyGreenstein {
        /// Asymmetry parameter (mean cosine), clamped to [−0.999, 0.999].
        g: f32,
    },
    /// Morel (1974) molecular scattering of sea water, 0.06225 (1 + 0.835 cos²ψ).
    Molecular,
    /// Fournier & Forand (1994), Proc. SPIE 2258, 194. Mobley et al. (2002), Appl. Opt. 41(6),
    /// 1035: n = 1.10, μ = 3.5835 fits Petzold's average particle phase function
    /// (b_b/b = 0.0183).
    FournierForand {
        /// Real refractive index of the particles relative to water, clamped to [1.01, 1.5].
        n: f32,
        /// Slope of the hyperbolic (Junge) size distribution, clamped to [3.01, 5].
        mu: f32,
    },
    /// Petzold (1972) measured VSF of one station, normalised so ∫₄π p dΩ = 1, interpolated
    /// linearly in ln p against angle between the tabulated angles.
    Petzold(PetzoldStation),
}

/// The linear-in-cos ψ model of the forward cone ψ < ψ_c (see the module doc).
struct Cone {
    cos_c: f64,
    /// 1 − cos ψ_c, computed without cancellation.
    width: f64,
    p_c: f64,
    slope: f64,
    mass: f64,
}

impl Cone {
    /// Cone continuous with `p_c` at ψ_c and holding the scattered fraction `mass`.
    fn new(psi_c: f64, p_c: f64, mass: f64) -> Cone {
        let width = 2.0 * (0.5 * psi_c).sin().powi(2);
        let mean = mass / (2.0 * PI * width);
        // p(μ) = p_c + slope (μ − cos ψ_c)/width, whose mean over the cone is p_c + slope/2.
        let slope = (2.0 * (mean - p_c)).max(0.0);
        Cone {
            cos_c: 1.0 - width,
            width,
            p_c,
            slope,
            mass,
        }
    }
    fn contains(&self, mu: f64) -> bool {
        mu > self.cos_c
    }
    fn eval(&self, mu: f64) -> f64 {
        self.p_c + self.slope * ((mu - self.cos_c) / self.width).clamp(0.0, 1.0)
    }
    /// Inverse of u = 2π∫_μ^1 p dμ' for u ∈ [0, mass]; with s = (1 − μ)/width this is
    /// u/(2π width) = (p_c + slope) s − slope s²/2, solved in the cancellation-free form.
    fn sample(&self, u: f64) -> f64 {
        let v = u / (2.0 * PI * self.width);
        let b = self.p_c + self.slope;
        let s = 2.0 * v / (b + (b * b - 2.0 * self.slope * v).max(0.0).sqrt());
        1.0 - s.clamp(0.0, 1.0) * self.width
    }
    /// 2π∫ μ p(μ) dμ over the cone (closed form of the linear model).
    fn first_moment(&self) -> f64 {
        let (w, a) = (self.width, self.slope);
        2.0 * PI * w * ((self.p_c + a / 2.0) - w * (self.p_c / 2.0 + a / 6.0))
    }
}

/// A Petzold station prepared for evaluation and sampling.
struct Tabulated {
    cone: Cone,
    psi: Vec<f64>,
    ln_p: Vec<f64>,
    /// Cumulative fraction `cdf[j]` scattered at angles up to acos(`cdf_mu[j]`).
    cdf_mu: Vec<f64>,
    cdf: Vec<f64>,
    mean_cos: f64,
    backscatter: f64,
}

/// Sub-steps (Simpson panels) per tabulated angle interval for the integrals and the CDF.
const SUBSTEPS: usize = 64;

impl Tabulated {
    fn build(rows: &data::PetzoldRows) -> Tabulated {
        let psi: Vec<f64> = rows.angle_deg.iter().map(|d| d.to_radians()).collect();
        let ln_b: Vec<f64> = rows.vsf.iter().map(|b| b.ln()).collect();
        let ln_beta = |x: f64| {
            let (i, t) = data::locate(&psi, x);
            ln_b[i] + t * (ln_b[i + 1] - ln_b[i])
        };
        // Panel integrals of 2π β sin ψ, 2π β cos ψ sin ψ (Simpson), in absolute units (m⁻¹).
        let f = |x: f64| 2.0 * PI * ln_beta(x).exp() * x.sin();
        let mut edges = Vec::new();
        let mut mass = Vec::new();
        let mut moment = Vec::new();
        for k in 0..psi.len() - 1 {
            let h = (psi[k + 1] - psi[k]) / SUBSTEPS as f64;
            for j in 0..SUBSTEPS {
                let a = psi[k] + j as f64 * h;
                let b = if j + 1 == SUBSTEPS { psi[k + 1] } else { a + h };
                let m = 0.5 * (a + b);
                let w = (b - a) / 6.0;
                mass.push(w * (f(a) + 4.0 * f(m) + f(b)));
                moment.push(w * (f(a) * a.cos() + 4.0 * f(m) * m.cos() + f(b) * b.cos()));
                edges.push((a, b));
            }
        }
        // Petzold (1972): cumulative integral at the first tabulated angle (0.1°) = cone content.
        let cone_abs = rows.integral[0];
        let total = cone_abs + mass.iter().sum::<f64>();
        let cone = Cone::new(psi[0], rows.vsf[0] / total, cone_abs / total);
        let mut cdf_mu = vec![psi[0].cos()];
        let mut cdf = vec![cone.mass];
        let mut acc = cone_abs;
        let mut back = 0.0;
        for (&(a, b), &m) in edges.iter().zip(&mass) {
            acc += m;
            cdf_mu.push(b.cos());
            cdf.push(acc / total);
            if a >= 0.5 * PI - 1e-12 {
                back += m / total;
            }
        }
        let mean_cos = cone.first_moment() + moment.iter().sum::<f64>() / total;
        Tabulated {
            cone,
            ln_p: ln_b.iter().map(|l| l - total.ln()).collect(),
            psi,
            cdf_mu,
            cdf,
            mean_cos,
            backscatter: back,
        }
    }

    fn eval(&self, mu: f64) -> f64 {
        if self.cone.contains(mu) {
            return self.cone.eval(mu);
        }
        let (i, t) = data::locate(&self.psi, mu.clamp(-1.0, 1.0).acos());
        (self.ln_p[i] + t * (self.ln_p[i + 1] - self.ln_p[i])).exp()
    }

    fn sample(&self, u: f64) -> f64 {
        if u <= self.cone.mass {
            return self.cone.sample(u);
        }
        let (j, t) = data::locate(&self.cdf, u.min(1.0));
        self.cdf_mu[j] + t * (self.cdf_mu[j + 1] - self.cdf_mu[j])
    }
}

fn petzold(station: PetzoldStation) -> &'static Tabulated {
    static TABLES: [OnceLock<Tabulated>; 3] = [const { OnceLock::new() }; 3];
    TABLES[station as usize].get_or_init(|| Tabulated::build(&data::petzold_rows(station.station_name())))
}

fn hg_g(g: f32) -> f64 {
    f64::from(g).clamp(-0.999, 0.999)
}

impl PhaseFunction {
    /// The Fournier–Forand fit to Petzold's average particle phase function (Mobley et al.
    /// (2002), Appl. Opt. 41(6), 1035: n = 1.10, μ = 3.5835).
    pub fn petzold_like_fournier_forand() -> PhaseFunction {
        PhaseFunction::FournierForand { n: 1.10, mu: 3.5835 }
    }

    /// Phase function value (sr⁻¹) at the cosine of the scattering angle.
    pub fn eval(&self, cos_angle: f32) -> f32 {
        let mu = f64::from(cos_angle).clamp(-1.0, 1.0);
        let p = match self {
            PhaseFunction::Isotropic => 1.0 / (4.0 * PI),
            PhaseFunction::HenyeyGreenstein { g } => {
                // Henyey & Greenstein (1941): (1 − g²) / (4π (1 + g² − 2gμ)^{3/2}).
                let g = hg_g(*g);
                (1.0 - g * g) / (4.0 * PI * (1.0 + g * g - 2.0 * g * mu).powf(1.5))
            }
            PhaseFunction::Molecular => MOREL_P0 * (1.0 + MOREL_K * mu * mu), // Morel (1974)
            PhaseFunction::FournierForand { n, mu: slope } => {
                let ff = Ff::new(*n, *slope);
                if mu > 1.0 - 2.0 * (0.5 * CONE_RAD).sin().powi(2) {
                    ff.cone().eval(mu) // same test as Cone::contains, without building it
                } else {
                    ff.phase(mu.acos())
                }
            }
            PhaseFunction::Petzold(s) => petzold(*s).eval(mu),
        };
        p as f32
    }

    /// Inverse-CDF sample of cos ψ for u ∈ [0, 1] (u = 0 → forward; see the module doc).
    pub fn sample_cos(&self, u: f32) -> f32 {
        let u = f64::from(u).clamp(0.0, 1.0);
        let mu = match self {
            PhaseFunction::Isotropic => 1.0 - 2.0 * u,
            PhaseFunction::HenyeyGreenstein { g } => {
                let g = hg_g(*g);
                if g.abs() < 1e-4 {
                    1.0 - 2.0 * u
                } else {
                    // Inverse of the HG CDF (e.g. Pharr, Jakob & Humphreys (2016), PBRT 3rd ed.
                    // §15.2.3), with u → 1 − u for the forward-first convention.
                    let q = (1.0 - g * g) / (1.0 + g - 2.0 * g * u);
                    (1.0 + g * g - q * q) / (2.0 * g)
                }
            }
            PhaseFunction::Molecular => {
                // Solve μ + kμ³ = (1 + k)(1 − 2u), k = 0.835/3 (exact CDF of Morel's shape), by
                // Cardano's formula for the depressed cubic μ³ + pμ + q = 0 (one real root).
                let k = MOREL_K / 3.0;
                let (p, q) = (1.0 / k, -(1.0 + k) * (1.0 - 2.0 * u) / k);
                let r = (q * q / 4.0 + p * p * p / 27.0).sqrt();
                (-q / 2.0 + r).cbrt() + (-q / 2.0 - r).cbrt()
            }
            PhaseFunction::FournierForand { n, mu } => Ff::new(*n, *mu).sample(u),
            PhaseFunction::Petzold(s) => petzold(*s).sample(u),
        };
        mu.clamp(-1.0, 1.0) as f32
    }

    /// Mean cosine g = ∫₄π cos ψ p dΩ (closed form or numerical quadrature).
    pub fn mean_cosine(&self) -> f32 {
        let g = match self {
            PhaseFunction::Isotropic | PhaseFunction::Molecular => 0.0,
            PhaseFunction::HenyeyGreenstein { g } => hg_g(*g),
            PhaseFunction::FournierForand { n, mu } => Ff::new(*n, *mu).mean_cos(),
            PhaseFunction::Petzold(s) => petzold(*s).mean_cos,
        };
        g as f32
    }

    /// Backscattered fraction B = 2π∫_{−1}^{0} p dμ (so b_b = B·b).
    pub fn backscatter_fraction(&self) -> f32 {
        let b = match self {
            PhaseFunction::Isotropic | PhaseFunction::Molecular => 0.5,
            PhaseFunction::HenyeyGreenstein { g } => {
                let g = hg_g(*g);
                if g.abs() < 1e-6 {
                    0.5
                } else {
                    // From the closed-form HG CDF at μ = 0.
                    (1.0 - g) / (2.0 * g) * ((1.0 + g) / (1.0 + g * g).sqrt() - 1.0)
                }
            }
            // Fournier & Forand (1994): B = 1 − F(90°).
            PhaseFunction::FournierForand { n, mu } => 1.0 - Ff::new(*n, *mu).cdf(0.5 * PI),
            PhaseFunction::Petzold(s) => petzold(*s).backscatter,
        };
        b as f32
    }
}

#[cfg(test)]
#[path = "phase_tests.rs"]
mod tests;
