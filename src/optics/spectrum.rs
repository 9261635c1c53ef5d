//! Spectral sampling of the renderer and conversion of band radiances to linear sRGB.
//!
//! The renderer carries radiance in a few wavelength bands ([`Bands`]); [`SpectralToRgb`] turns
//! them into linear sRGB through the CIE 1931 2° observer. The XYZ→sRGB matrix is derived from the
//! sRGB primaries (IEC 61966-2-1:1999; ITU-R BT.709-6: R 0.64,0.33; G 0.30,0.60; B 0.15,0.06) and
//! the white point of the *tabulated* D65 integrated with the tabulated CMFs (xy = 0.31272,
//! 0.32903, as CIE 015:2018 gives), rather than the rounded 4-digit matrix of the standard (which
//! it matches to ~1e-4): with it, the full-resolution D65 spectrum maps to r = g = b exactly.

use std::sync::OnceLock;

use super::data;

/// Wavelength bands, nm: band i is `centres[i] ± widths[i]/2`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bands {
    /// Each band's centre wavelength, nm.
    pub centres: Vec<f32>,
    /// Each band's width, nm.
    pub widths: Vec<f32>,
}

impl Bands {
    /// `n` equal intervals of [lo, hi], centres at their middles. The renderer's default is
    /// `uniform(3, 400.0, 700.0)` (see [`Default`]).
    pub fn uniform(n: usize, lo_nm: f32, hi_nm: f32) -> Bands {
        let w = (hi_nm - lo_nm) / n.max(1) as f32;
        Bands {
            centres: (0..n).map(|i| lo_nm + (i as f32 + 0.5) * w).collect(),
            widths: vec![w; n],
        }
    }

    /// Number of bands.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Whether there are no bands.
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }

    /// Lower and upper edge of band `i`, nm.
    pub fn edges(&self, i: usize) -> (f32, f32) {
        let h = 0.5 * self.widths[i];
        (self.centres[i] - h, self.centres[i] + h)
    }
}

impl Default for Bands {
    /// Three bands of 100 nm: 400–500, 500–600, 600–700 nm.
    fn default() -> Self {
        Bands::uniform(3, 400.0, 700.0)
    }
}

/// CIE 1931 2° colour-matching functions x̄, ȳ, z̄ (CIE 015:2018 table, 1 nm, linear between
/// rows), zero outside 360–830 nm.
pub fn cie_xyz_bar(lambda_nm: f32) -> [f32; 3] {
    let v = data::cmf().eval(f64::from(lambda_nm), false);
    [v[0] as f32, v[1] as f32, v[2] as f32]
}

/// CIE standard illuminant D65 (CIE 015:2018, 5 nm, linear between rows), relative spectral power
/// normalised to 1.0 at 560 nm; zero outside 300–780 nm.
pub fn d65(lambda_nm: f32) -> f32 {
    (data::d65_table().eval(f64::from(lambda_nm), false)[0] / 100.0) as f32
}

/// ∫ f(λ) [x̄ ȳ z̄](λ) dλ by the trapezoid rule on the 1 nm CMF grid (360–830 nm).
pub(crate) fn integrate_with_cmf(f: impl Fn(f64) -> f64) -> [f64; 3] {
    let t = data::cmf();
    let mut out = [0.0; 3];
    for (w, y) in t.xs.windows(2).zip(t.ys.windows(2)) {
        let (fa, fb) = (f(w[0]), f(w[1]));
        for k in 0..3 {
            out[k] += 0.5 * (fa * y[0][k] + fb * y[1][k]) * (w[1] - w[0]);
        }
    }
    out
}

struct Matrices {
    xyz_to_rgb: [[f64; 3]; 3],
    rgb_to_xyz: [[f64; 3]; 3],
    /// XYZ of the D65 table (relative, 1 at 560 nm) over the full CMF range.
    d65_xyz: [f64; 3],
}

fn mul(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

fn invert(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, k: usize| {
        let (r1, r2, k1, k2) = ((r + 1) % 3, (r + 2) % 3, (k + 1) % 3, (k + 2) % 3);
        m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut out = [[0.0; 3]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (k, v) in row.iter_mut().enumerate() {
            *v = c(k, r) / det;
        }
    }
    out
}

fn matrices() -> &'static Matrices {
    static M: OnceLock<Matrices> = OnceLock::new();
    M.get_or_init(|| {
        let d65_xyz = integrate_with_cmf(|l| f64::from(d65(l as f32)));
        let white = d65_xyz.map(|v| v / d65_xyz[1]);
        // IEC 61966-2-1:1999 / ITU-R BT.709 primaries; columns = XYZ of each primary (Y = 1),
        // scaled so that r = g = b = 1 gives the white (SMPTE RP 177-1993 derivation).
        let prim = [(0.64, 0.33), (0.30, 0.60), (0.15, 0.06)];
        let mut p = [[0.0; 3]; 3];
        for (k, (x, y)) in prim.iter().enumerate() {
            p[0][k] = x / y;
            p[1][k] = 1.0;
            p[2][k] = (1.0 - x - y) / y;
        }
        let s = mul(&invert(&p), white);
        let mut rgb_to_xyz = p;
        for row in rgb_to_xyz.iter_mut() {
            for (k, v) in row.iter_mut().enumerate() {
                *v *= s[k];
            }
        }
        Matrices {
            xyz_to_rgb: invert(&rgb_to_xyz),
            rgb_to_xyz,
            d65_xyz,
        }
    })
}

/// CIE XYZ → linear sRGB (D65 white; see the module doc for the matrix).
pub fn xyz_to_linear_srgb(xyz: [f32; 3]) -> [f32; 3] {
    mul(&matrices().xyz_to_rgb, xyz.map(f64::from)).map(|v| v as f32)
}

/// Linear sRGB → CIE XYZ (inverse of [`xyz_to_linear_srgb`]).
pub fn linear_srgb_to_xyz(rgb: [f32; 3]) -> [f32; 3] {
    mul(&matrices().rgb_to_xyz, rgb.map(f64::from)).map(|v| v as f32)
}

/// CIE 1931 chromaticity (x, y) of a linear sRGB colour; the white point's for black.
pub fn chromaticity(rgb_linear: [f32; 3]) -> [f32; 2] {
    let [x, y, z] = mul(&matrices().rgb_to_xyz, rgb_linear.map(f64::from));
    let s = x + y + z;
    if s.abs() < 1e-30 {
        let w = matrices().d65_xyz;
        let s = w[0] + w[1] + w[2];
        return [(w[0] / s) as f32, (w[1] / s) as f32];
    }
    [(x / s) as f32, (y / s) as f32]
}

/// Converts band values (spectral radiance at band centres, W m⁻² sr⁻¹ nm⁻¹, each standing for
/// its band's average) to linear sRGB with D65 white.
///
/// XYZ = Σ_i L_i ∫_band_i (x̄, ȳ, z̄) dλ, without the 683 lm/W factor (so Y is in W m⁻² sr⁻¹,
/// luminous-weighted), then the matrix of the module doc. With few bands this is coarse, so a
/// diagonal von Kries-style correction k (per sRGB channel, computed once in [`new`]) rescales the
/// result so that the D65 spectrum sampled at the band centres maps exactly to the sRGB of the
/// full-resolution (1 nm, 360–830 nm) D65 integral, which is neutral: white stays white. It also
/// restores the luminance lost outside the bands. [`weights`] gives the final per-band linear map.
///
/// [`new`]: SpectralToRgb::new
/// [`weights`]: SpectralToRgb::weights
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralToRgb {
    weights: Vec<[f32; 3]>,
    correction: [f32; 3],
}

impl SpectralToRgb {
    /// Builds the conversion for `bands`.
    pub fn new(bands: &Bands) -> Self {
        let m = matrices();
        let raw: Vec<[f64; 3]> = (0..bands.len())
            .map(|i| {
                let (lo, hi) = bands.edges(i);
                mul(&m.xyz_to_rgb, data::cmf().integrate(f64::from(lo), f64::from(hi)))
            })
            .collect();
        let mut sampled = [0.0; 3];
        for (i, r) in raw.iter().enumerate() {
            let s = f64::from(d65(bands.centres[i]));
            for k in 0..3 {
                sampled[k] += s * r[k];
            }
        }
        let target = mul(&m.xyz_to_rgb, m.d65_xyz);
        // A channel the bands cannot see (sampled ≈ 0 or of the wrong sign) is left uncorrected.
        let k = [0, 1, 2].map(|c| {
            if sampled[c] > 1e-6 * target[c].abs() && target[c] > 0.0 {
                target[c] / sampled[c]
            } else {
                1.0
            }
        });
        SpectralToRgb {
            weights: raw.iter().map(|r| [0, 1, 2].map(|c| (k[c] * r[c]) as f32)).collect(),
            correction: k.map(|v| v as f32),
        }
    }

    /// Linear sRGB of the band values; panics if `values.len()` differs from the band count.
    pub fn to_linear_srgb(&self, values: &[f32]) -> [f32; 3] {
        assert_eq!(values.len(), self.weights.len(), "one value per band");
        let mut out = [0.0_f64; 3];
        for (v, w) in values.iter().zip(&self.weights) {
            for k in 0..3 {
                out[k] += f64::from(*v) * f64::from(w[k]);
            }
        }
        out.map(|v| v as f32)
    }

    /// Per band, the final linear map (rgb += value · weight), correction included — for GPUs.
    pub fn weights(&self) -> Vec<[f32; 3]> {
        self.weights.clone()
    }

    /// The diagonal white correction k applied per sRGB channel.
    pub fn correction(&self) -> [f32; 3] {
        self.correction
    }
}

#[cfg(test)]
#[path = "spectrum_tests.rs"]
mod tests;
