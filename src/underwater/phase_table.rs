//! §4.1 the volume scattering function β(α) (m⁻¹ sr⁻¹) of a band group as a 1 × N RGBA32F
//! texture, for the light shafts' per-fragment evaluation (`underwater.phase_at = "fragment"`).
//!
//! Texel i holds β at the scattering angle α_i = π u², u = i / (N − 1): the quadratic map puts
//! the texels densest at the forward peak (Δα = 1.9 × 10⁻⁷ rad at 0, 0.002° at Petzold's first
//! tabulated angle 0.1°, 0.09° at 180°). The shader (`glsl/underwater/shafts.frag`)
//! finds α = atan(|r × ω|, r · ω) (accurate near 0, unlike acos) and interpolates linearly
//! between the two texels by hand (texelFetch), so no texture-filter precision is involved.
//! [`PhaseTable::lookup`] is the same lookup on the CPU; the table's values are
//! `Iop::vsf`, the function the vertex path and the reference use.
use super::model::BandOptics;

/// Texels of the table.
pub const TEXELS: usize = 4096;

/// The scattering angle of texel position `u` ∈ [0, 1]: α = π u².
fn alpha_of(u: f32) -> f32 {
    std::f32::consts::PI * u * u
}

/// β(α_i) for the four bands of one group, texel-major RGBA (zero past the last band).
pub struct PhaseTable {
    pub rgba: Vec<f32>,
}

impl PhaseTable {
    pub fn new(bands: &[BandOptics], group: usize) -> PhaseTable {
        let mut rgba = vec![0.0; 4 * TEXELS];
        for i in 0..TEXELS {
            let cos_a = alpha_of(i as f32 / (TEXELS - 1) as f32).cos();
            for k in 0..4 {
                if let Some(b) = bands.get(group * 4 + k) {
                    rgba[4 * i + k] = b.iop.vsf(cos_a);
                }
            }
        }
        PhaseTable { rgba }
    }

    /// β at scattering angle `alpha` (radians) for channel `k`: the shader's lookup.
    pub fn lookup(&self, alpha: f32, k: usize) -> f32 {
        let x = (alpha.clamp(0.0, std::f32::consts::PI) / std::f32::consts::PI).sqrt() * (TEXELS - 1) as f32;
        let i = (x.floor() as usize).min(TEXELS - 2);
        let f = x - i as f32;
        self.rgba[4 * i + k] * (1.0 - f) + self.rgba[4 * (i + 1) + k] * f
    }
}
