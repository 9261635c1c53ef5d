//! §4.1 the volume scattering function β(α) (m⁻¹ sr⁻¹) of a band group as a 1 × N RGBA32F
//! texture, for the light shafts' per-fragment evaluation (`underwater.phase_at = "fragment"`).
//!
//! Texel i holds β at the scattering angle α_i with sin(α_i / 2) = u², u = i / (N − 1): the map
//! puts the texels densest at the forward peak (α ≈ 2u² there: Δα = 1.2 × 10⁻⁷ rad at 0,
//! 0.0015° at Petzold's first tabulated angle 0.1°; 3.6° at 180°, where β is flat). The shader
//! (`glsl/underwater/shafts_common.glsl`) finds u from the unit beam direction r and the unit
//! direction to the eye ω as u = √(|r − ω| / 2), since |r − ω| = 2 sin(α/2): one length and
//! one square root a fragment, no inverse trigonometric function, and |r − ω| keeps its
//! absolute precision at the forward peak (unlike acos(r · ω)). One linearly filtered fetch
//! interpolates between the two texels (llvmpipe filters float textures in float; hardware
//! with 8-bit filter weights is off by at most 1/512 of one texel's step, < 10⁻⁴ of β).
//! [`PhaseTable::lookup`] is the same lookup on the CPU; the table's values are `Iop::vsf`,
//! the function the vertex path and the reference use.
#[cfg(test)]
use glam::Vec3;

use crate::water_light::BandOptics;

/// Texels of the table.
pub(super) const TEXELS: usize = 4096;

/// cos α at texel position `u` ∈ [0, 1], sin(α/2) = u²: cos α = 1 − 2 sin²(α/2) = 1 − 2u⁴.
fn cos_alpha_of(u: f64) -> f32 {
    (1.0 - 2.0 * u.powi(4)) as f32
}

/// β(α_i) for the four bands of one group, texel-major RGBA (zero past the last band).
pub(super) struct PhaseTable {
    /// β(α_i) of channel k at `4 i + k`, m⁻¹ sr⁻¹.
    pub(super) rgba: Vec<f32>,
}

impl PhaseTable {
    /// The table of band group `group` of `bands`.
    pub(super) fn new(bands: &[BandOptics], group: usize) -> PhaseTable {
        let mut rgba = vec![0.0; 4 * TEXELS];
        for i in 0..TEXELS {
            let cos_a = cos_alpha_of(i as f64 / (TEXELS - 1) as f64);
            for k in 0..4 {
                if let Some(b) = bands.get(group * 4 + k) {
                    rgba[4 * i + k] = b.iop.vsf(cos_a);
                }
            }
        }
        PhaseTable { rgba }
    }

    /// β between the unit beam direction `r` and the unit direction to the eye `to_eye`, for
    /// channel `k`: the shader's lookup (for the tests).
    #[cfg(test)]
    fn lookup(&self, r: Vec3, to_eye: Vec3, k: usize) -> f32 {
        let x = (0.5 * (r - to_eye).length()).sqrt() * (TEXELS - 1) as f32;
        let i = (x as usize).min(TEXELS - 2);
        let f = x - i as f32;
        self.rgba[4 * i + k] * (1.0 - f) + self.rgba[4 * (i + 1) + k] * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::phase::{PetzoldStation, PhaseFunction};
    use crate::optics::water::Iop;

    /// The table's lookup against β itself, over the scattering angles 0.5°–180° (Petzold's
    /// turbid-harbour water: β falls by ~10³ from 0.5° to 90°). Below ~0.3° `Iop::vsf`'s own
    /// argument, cos α in f32, is quantised (1 − cos α ≈ 10⁻⁵ against a step of 6 × 10⁻⁸) and
    /// steps by several per cent between neighbouring angles, so it is no reference there.
    #[test]
    fn lookup_matches_the_volume_scattering_function() {
        let b = 1.824;
        let iop = Iop {
            a: 0.3,
            b,
            components: vec![(b, PhaseFunction::Petzold(PetzoldStation::TurbidHarbour))],
        };
        let band = BandOptics {
            lambda: 530.0,
            n: 1.34,
            c: iop.c(),
            k_d: 0.4,
            e_sun: 1.0,
            e_amb0: 0.0,
            floor_albedo: 0.0,
            iop: iop.clone(),
        };
        let table = PhaseTable::new(&[band], 0);
        let r = Vec3::new(0.3, -0.2, -0.93).normalize();
        let side = r.any_orthonormal_vector();
        let mut worst = 0.0f32;
        let mut n = 0;
        let mut deg = 0.5f32;
        while deg <= 180.0 {
            let a = deg.to_radians();
            let to_eye = (r * a.cos() + side * a.sin()).normalize();
            let exact = iop.vsf(r.dot(to_eye));
            let got = table.lookup(r, to_eye, 0);
            worst = worst.max((got / exact - 1.0).abs());
            n += 1;
            deg *= 1.01;
        }
        assert!(n > 400);
        assert!(worst < 0.003, "worst relative error {worst}");
    }
}
