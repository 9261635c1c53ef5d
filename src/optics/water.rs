//! Inherent optical properties (IOPs) of sea water by wavelength: absorption a, scattering b and
//! the phase function of each scattering component, for pure sea water, the Jerlov water types
//! and custom wavelength-independent media.
//!
//! Data choices (see also `assets/optics/README.md`):
//! * Pure sea water: a = pure-water absorption of Williamson & Hollins (2022) (after Buiteveld
//!   et al. 1994), b = Morel (1974) sea-water scattering with Morel's molecular phase function.
//! * Jerlov types: a and b from Williamson & Hollins (2022), linear in wavelength between the
//!   1 nm rows (end values held outside 300–800 nm). That dataset's `a` is the *total*
//!   absorption, pure water included: at every wavelength and type it is ≥ the pure-water a_w of
//!   the same dataset (to its 3-figure rounding; tested below), e.g. IB at 680 nm a = 0.436 m⁻¹
//!   vs a_w = 0.432 m⁻¹, and above ~720 nm the modelled a of the clear types is a_w itself. Its
//!   `status` column marks 412–715 nm as measured and the rest as modelled.
//! * Jerlov scattering split: molecular b_w = Morel (1974) with the molecular phase function, and
//!   particles b_p = b − b_w with Petzold's measured phase function — clear-ocean station
//!   (AUTEC 7) for the oceanic types IB, II, III and the coastal station (HAOCE 11) for 1C, 3C,
//!   5C. Petzold's VSFs are of whole sea water, so their shapes include ~2 % (AUTEC 7) or ~1 %
//!   (HAOCE 11) molecular scattering; this small double count of b_w's shape is accepted.

use std::fmt;
use std::str::FromStr;

use super::data;
use super::phase::{PetzoldStation, PhaseFunction};

/// Jerlov (1976), Marine Optics, water types as tabulated by Williamson & Hollins (2022):
/// oceanic IB, II, III and coastal 1C, 3C, 5C.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JerlovType {
    /// Oceanic IB (clearest oceanic of the set).
    IB,
    /// Oceanic II.
    II,
    /// Oceanic III.
    III,
    /// Coastal 1C (clearest coastal).
    C1,
    /// Coastal 3C.
    C3,
    /// Coastal 5C.
    C5,
}

impl JerlovType {
    /// All types, clearest first within each group.
    pub const ALL: [JerlovType; 6] = [
        JerlovType::IB,
        JerlovType::II,
        JerlovType::III,
        JerlovType::C1,
        JerlovType::C3,
        JerlovType::C5,
    ];

    /// Label as used by Jerlov and in the dataset: "IB", "II", "III", "1C", "3C", "5C".
    pub fn label(self) -> &'static str {
        match self {
            JerlovType::IB => "IB",
            JerlovType::II => "II",
            JerlovType::III => "III",
            JerlovType::C1 => "1C",
            JerlovType::C3 => "3C",
            JerlovType::C5 => "5C",
        }
    }

    /// Whether this is a coastal type (1C, 3C, 5C).
    pub fn is_coastal(self) -> bool {
        matches!(self, JerlovType::C1 | JerlovType::C3 | JerlovType::C5)
    }

    /// Petzold station whose phase function is used for this type's particles.
    pub fn particle_station(self) -> PetzoldStation {
        if self.is_coastal() {
            PetzoldStation::Coastal
        } else {
            PetzoldStation::ClearOcean
        }
    }
}

/// Error of [`JerlovType::from_str`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown Jerlov water type {0:?} (expected IB, II, III, 1C, 3C or 5C)")]
pub struct ParseJerlovTypeError(pub String);

impl FromStr for JerlovType {
    type Err = ParseJerlovTypeError;

    /// Case-insensitive "IB", "II", "III", "1C", "3C", "5C" (also "C1", "C3", "C5").
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_uppercase().as_str() {
            "IB" => Ok(JerlovType::IB),
            "II" => Ok(JerlovType::II),
            "III" => Ok(JerlovType::III),
            "1C" | "C1" => Ok(JerlovType::C1),
            "3C" | "C3" => Ok(JerlovType::C3),
            "5C" | "C5" => Ok(JerlovType::C5),
            _ => Err(ParseJerlovTypeError(s.to_string())),
        }
    }
}

impl fmt::Display for JerlovType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// A water body's optical model.
#[derive(Clone, Debug, PartialEq)]
pub enum WaterModel {
    /// Pure sea water (see the module doc).
    PureSea,
    /// A Jerlov water type (see the module doc).
    Jerlov(JerlovType),
    /// Wavelength-independent a, b (m⁻¹) with one phase function — for analytic test scenes.
    Custom {
        /// Absorption coefficient, m⁻¹.
        a: f32,
        /// Scattering coefficient, m⁻¹.
        b: f32,
        /// The normalised phase function of all scattering.
        phase: PhaseFunction,
    },
}

/// Inherent optical properties at one wavelength.
#[derive(Clone, Debug)]
pub struct Iop {
    /// Absorption coefficient, m⁻¹.
    pub a: f32,
    /// Scattering coefficient, m⁻¹; equals the sum of the components' b_i.
    pub b: f32,
    /// Scattering split into components (b_i in m⁻¹, normalised phase function).
    pub components: Vec<(f32, PhaseFunction)>,
}

impl Iop {
    /// Beam attenuation c = a + b, m⁻¹.
    pub fn c(&self) -> f32 {
        self.a + self.b
    }

    /// Single-scattering albedo b/c (0 for a non-attenuating medium).
    pub fn albedo(&self) -> f32 {
        let c = self.c();
        if c > 0.0 {
            self.b / c
        } else {
            0.0
        }
    }

    /// Volume scattering function β(ψ) = Σ b_i p_i(ψ), m⁻¹ sr⁻¹.
    pub fn vsf(&self, cos_angle: f32) -> f32 {
        self.components.iter().map(|(b, p)| b * p.eval(cos_angle)).sum()
    }

    /// Phase function of the mixture β/b, sr⁻¹ (isotropic 1/4π when b = 0).
    pub fn phase(&self, cos_angle: f32) -> f32 {
        if self.b > 0.0 {
            self.vsf(cos_angle) / self.b
        } else {
            PhaseFunction::Isotropic.eval(cos_angle)
        }
    }

    /// Samples cos ψ of the mixture: `u_component` ∈ [0, 1) picks component i with probability
    /// b_i/b, then `u` samples that component's phase function.
    pub fn sample_cos(&self, u_component: f32, u: f32) -> f32 {
        let total: f32 = self.components.iter().map(|(b, _)| b).sum();
        if total <= 0.0 {
            return PhaseFunction::Isotropic.sample_cos(u);
        }
        let target = u_component.clamp(0.0, 1.0) * total;
        let mut acc = 0.0;
        for (b, p) in &self.components {
            acc += b;
            if target < acc && *b > 0.0 {
                return p.sample_cos(u);
            }
        }
        let last = self.components.iter().rev().find(|(b, _)| *b > 0.0);
        last.map_or(PhaseFunction::Isotropic.sample_cos(u), |(_, p)| p.sample_cos(u))
    }

    /// Mean cosine of the mixture, Σ b_i g_i / b.
    pub fn mean_cosine(&self) -> f32 {
        if self.b <= 0.0 {
            return 0.0;
        }
        let s: f32 = self.components.iter().map(|(b, p)| b * p.mean_cosine()).sum();
        s / self.b
    }

    /// Backscattering coefficient b_b = Σ b_i B_i, m⁻¹.
    pub fn backscattering(&self) -> f32 {
        self.components.iter().map(|(b, p)| b * p.backscatter_fraction()).sum()
    }
}

impl WaterModel {
    /// IOPs at wavelength λ (nm).
    pub fn iop(&self, lambda_nm: f32) -> Iop {
        match self {
            WaterModel::PureSea => {
                let bw = morel_seawater_scattering(lambda_nm);
                Iop {
                    a: pure_water_absorption(lambda_nm),
                    b: bw,
                    components: vec![(bw, PhaseFunction::Molecular)],
                }
            }
            WaterModel::Jerlov(t) => {
                let [a, b] = data::jerlov_ab(t.label()).eval(f64::from(lambda_nm), true);
                let (a, b) = (a as f32, b as f32);
                let bw = morel_seawater_scattering(lambda_nm).min(b);
                let bp = b - bw;
                Iop {
                    a,
                    b,
                    components: vec![
                        (bw, PhaseFunction::Molecular),
                        (bp, PhaseFunction::Petzold(t.particle_station())),
                    ],
                }
            }
            WaterModel::Custom { a, b, phase } => Iop {
                a: *a,
                b: *b,
                components: vec![(*b, phase.clone())],
            },
        }
    }
}

/// Absorption of pure water a_w(λ), m⁻¹: Williamson & Hollins (2022) table (after Buiteveld et
/// al. (1994), Proc. SPIE 2258, 174), linear between its 1 nm rows, end values held outside
/// 300–800 nm.
pub fn pure_water_absorption(lambda_nm: f32) -> f32 {
    data::pure_water_aw().eval(f64::from(lambda_nm), true)[0] as f32
}

/// Scattering of pure sea water b_w(λ) = 0.00288 (λ / 500 nm)^−4.32 m⁻¹ — Morel (1974), in
/// Jerlov & Steemann Nielsen (eds.), Optical Aspects of Oceanography, Academic Press, p. 1–24.
pub fn morel_seawater_scattering(lambda_nm: f32) -> f32 {
    0.00288 * (lambda_nm / 500.0).powf(-4.32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pure_water_absorption_matches_the_table() {
        // The embedded table's own values (williamson2022_aw.csv): 0.0104 at 440 nm and 0.4318
        // at 680 nm. NB: the data README's rule of thumb "a_w(440) ≈ 0.006" does not hold for
        // this table, which reaches 0.0058 only at 400 nm; the red/blue contrast is ~40×.
        assert!((pure_water_absorption(440.0) - 0.0104).abs() < 1e-6);
        assert!((pure_water_absorption(680.0) - 0.4318).abs() < 1e-6);
        assert!((pure_water_absorption(680.0) - 0.46).abs() < 0.05);
        assert!((pure_water_absorption(400.0) - 0.0058).abs() < 1e-6);
        // Linear between rows: halfway between 440 (0.0104) and 441.
        let mid = pure_water_absorption(440.5);
        let (lo, hi) = (pure_water_absorption(440.0), pure_water_absorption(441.0));
        assert!((mid - 0.5 * (lo + hi)).abs() < 1e-7);
        assert!(pure_water_absorption(680.0) / pure_water_absorption(440.0) > 30.0);
        // Clamped outside the table.
        assert_eq!(pure_water_absorption(200.0), pure_water_absorption(300.0));
    }

    #[test]
    fn morel_scattering() {
        assert!((morel_seawater_scattering(500.0) - 0.00288).abs() < 1e-9);
        let ratio = morel_seawater_scattering(400.0) / morel_seawater_scattering(800.0);
        assert!((ratio - 2f32.powf(4.32)).abs() < 1e-3);
    }

    #[test]
    fn jerlov_parse_and_display() {
        for t in JerlovType::ALL {
            assert_eq!(t.to_string().parse::<JerlovType>().unwrap(), t);
            assert_eq!(t.to_string().to_lowercase().parse::<JerlovType>().unwrap(), t);
        }
        assert_eq!("5c".parse::<JerlovType>().unwrap(), JerlovType::C5);
        assert_eq!(" iii ".parse::<JerlovType>().unwrap(), JerlovType::III);
        assert_eq!(JerlovType::C1.to_string(), "1C");
        assert!("IV".parse::<JerlovType>().is_err());
        assert!("".parse::<JerlovType>().is_err());
    }

    #[test]
    fn jerlov_values_and_split() {
        let iop = WaterModel::Jerlov(JerlovType::IB).iop(440.0);
        assert!((iop.a - 0.0423).abs() < 1e-6 && (iop.b - 0.136).abs() < 1e-6);
        let iop = WaterModel::Jerlov(JerlovType::C5).iop(550.0);
        assert!((iop.a - 0.159).abs() < 1e-6 && (iop.b - 1.19).abs() < 1e-6);
        for t in JerlovType::ALL {
            for l in (300..=800).step_by(5) {
                let l = l as f32;
                let iop = WaterModel::Jerlov(t).iop(l);
                let sum: f32 = iop.components.iter().map(|(b, _)| b).sum();
                assert!((sum - iop.b).abs() < 1e-6 * iop.b.max(1.0), "{t} {l}");
                assert!(iop.components.iter().all(|(b, _)| *b >= 0.0));
                // Total absorption includes pure water (to the 3 significant figures the dataset
                // gives; above 715 nm its modelled a is a_w rounded, up to 0.3 % below it).
                assert!(iop.a >= 0.995 * pure_water_absorption(l), "{t} {l}: a < a_w");
                assert!(iop.components[0].0 == morel_seawater_scattering(l).min(iop.b));
            }
            let particles = &WaterModel::Jerlov(t).iop(500.0).components[1].1;
            let want = if t.is_coastal() {
                PetzoldStation::Coastal
            } else {
                PetzoldStation::ClearOcean
            };
            assert_eq!(particles, &PhaseFunction::Petzold(want));
        }
        // Turbidity ordering at 500 nm.
        let c: Vec<f32> = JerlovType::ALL
            .iter()
            .map(|t| WaterModel::Jerlov(*t).iop(500.0).c())
            .collect();
        assert!(c.windows(2).all(|w| w[0] < w[1]), "{c:?}");
    }

    #[test]
    fn mixture_phase_and_sampling() {
        let iop = WaterModel::Jerlov(JerlovType::II).iop(500.0);
        let b90 = iop.components[0].0 * PhaseFunction::Molecular.eval(0.0)
            + iop.components[1].0 * iop.components[1].1.eval(0.0);
        assert!((iop.vsf(0.0) - b90).abs() < 1e-9);
        assert!((iop.phase(0.0) - b90 / iop.b).abs() < 1e-7);
        // Component choice follows b_i/b: below b_w/b the molecular sampler is used.
        let bw_frac = iop.components[0].0 / iop.b;
        let particles = &iop.components[1].1;
        for k in 0..100 {
            let u = (k as f32 + 0.5) / 100.0;
            let mol = PhaseFunction::Molecular.sample_cos(u);
            assert_eq!(iop.sample_cos(0.5 * bw_frac, u), mol);
            assert_eq!(
                iop.sample_cos(bw_frac + 0.5 * (1.0 - bw_frac), u),
                particles.sample_cos(u)
            );
        }
        assert!(iop.sample_cos(0.5 * bw_frac, 0.5).abs() < 1e-6);
        assert!(iop.sample_cos(0.999, 0.5) > 0.9, "particles: forward peaked");
        let g = iop.mean_cosine();
        assert!(g > 0.8 && g < 0.95, "{g}");
    }

    #[test]
    fn pure_sea_and_custom() {
        let iop = WaterModel::PureSea.iop(450.0);
        assert_eq!(iop.a, pure_water_absorption(450.0));
        assert_eq!(iop.b, morel_seawater_scattering(450.0));
        assert!((iop.c() - iop.a - iop.b).abs() < 1e-9);
        assert!((iop.backscattering() - 0.5 * iop.b).abs() < 1e-9);
        let m = WaterModel::Custom {
            a: 0.1,
            b: 0.2,
            phase: PhaseFunction::HenyeyGreenstein { g: 0.8 },
        };
        for l in [400.0, 550.0, 700.0] {
            let iop = m.iop(l);
            assert_eq!((iop.a, iop.b, iop.c()), (0.1, 0.2, 0.1 + 0.2));
            assert!((iop.phase(0.3) - PhaseFunction::HenyeyGreenstein { g: 0.8 }.eval(0.3)).abs() < 1e-6);
            assert!((iop.albedo() - 2.0 / 3.0).abs() < 1e-6);
        }
        let empty = WaterModel::Custom {
            a: 0.1,
            b: 0.0,
            phase: PhaseFunction::Isotropic,
        }
        .iop(500.0);
        assert!((empty.phase(0.2) - 1.0 / (4.0 * std::f32::consts::PI)).abs() < 1e-7);
        assert_eq!(empty.sample_cos(0.3, 0.25), 0.5);
    }
}
