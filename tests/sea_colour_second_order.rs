//! §3's second order for every water the scene format offers (issue #22 §1), tier: the GPU
//! against the CPU reference. `tests/scenes/sea_colour_reference_flat.toml` (a sea seen from
//! 8 m up, the rays 0°–25° from the nadir, lit by the sun alone, no floor) on a 16 m mesh of
//! half-metre cells, in water with a = 0.1, b = 0.4 m⁻¹ and each phase function, the
//! sun at 0°, 30° and 60°, over a flat sea and a wavy one, at the presets' settings (24 planes
//! × 2 m — refined to 0.2 m by the water's c —, 4 × 8 directions, every second vertex), 12 × 8
//! pixels: the GPU's second order (the image with it less the image without scattering)
//! against the reference's brute-force second order, by the ratio of their means and the
//! per-pixel relative RMSE over every pixel and band.
//!
//! Measured (llvmpipe), the largest |mean − 1| and RMSE over the three suns and both surfaces,
//! corrected method (before it, the same comparison of HG g 0.8 over the flat sea had an RMSE
//! of 13.4% with the sun at 30°, 7.9% at 60°):
//!
//! | phase function | mean | RMSE |
//! |---|---|---|
//! | HG g −0.3 | 0.86% | 1.08% |
//! | HG g 0.5 | 0.48% | 0.77% |
//! | HG g 0.8 | 0.44% | 0.61% |
//! | HG g 0.95 | 0.54% | 0.56% |
//! | Fournier–Forand | 0.34% | 0.46% |
//! | Petzold clear | 0.23% | 0.48% |
//! | Petzold coastal | 0.18% | 0.51% |
//! | Petzold harbour | 0.26% | 0.50% |
//! | molecular | 0.66% | 0.93% |
//! | isotropic (= HG g 0) | 0.87% | 1.12% |
//!
//! The largest are mostly the sun at 60° over the waves, where the slab of each plane and the
//! per-vertex maps add theirs to the directions'. The whole test: about 70 s on this machine.
//!
//! The thesis method (Eq. (1) as published: β and L1 at the centres of a (θ, φ) grid about the
//! vertical) is pinned on the case, HG g 0.8 with the sun at 30° over the flat sea: at
//! the presets' 4 × 8 directions its second order is +36.5% in the mean (RMSE 37.0%), at the
//! defaults' 8 × 16 −0.8% (RMSE 3.1%: a direction near the sun's refracted beam samples its
//! forward peak at one point, so the error changes sign from pixel to pixel).
mod common;

use waterlight::gl::BackendChoice;
use waterlight::reference::sea_colour::{render as reference, ReferenceOptions};
use waterlight::scene::Scene;
use waterlight::sea_colour::{Scattering, SeaColour};

/// The scene format's phase functions, as `[water]` lines.
const PHASES: [&str; 10] = [
    "phase = \"hg\"\ng = -0.3",
    "phase = \"hg\"\ng = 0.5",
    "phase = \"hg\"\ng = 0.8",
    "phase = \"hg\"\ng = 0.95",
    "phase = \"fournier-forand\"",
    "phase = \"petzold-clear\"",
    "phase = \"petzold-coastal\"",
    "phase = \"petzold-harbour\"",
    "phase = \"molecular\"",
    "phase = \"isotropic\"",
];

/// The presets' sampling.
const PRESET_SAMPLING: &str = "planes = 24\nspacing = 2.0\nn_theta = 4\nn_phi = 8\nmap_stride = 2";

/// The mesh: 16 m, half-metre cells.
const MESH: &str = "min = [-8.0, -8.0]\nmax = [8.0, 8.0]\ncells = [32, 32]\n";

/// Two crossing swells 6 m and 5 m long, 8 and 5 cm high.
const WAVES: &str = "[[surface.waves]]\namplitude = 0.08\nwavelength = 6.0\ndirection_deg = 10.0\n\
    [[surface.waves]]\namplitude = 0.05\nwavelength = 5.0\ndirection_deg = 75.0\n";

/// The scene: `method`, water of `phase`, the sun `sun` degrees from the zenith, `sampling`
/// in `[sea_colour]`, the waves if `wavy`, at 8 × 6 pixels.
fn scene(method: &str, phase: &str, sun: f32, wavy: bool, sampling: &str) -> Scene {
    let tables = format!(
        "method = \"{method}\"\npipeline = \"sea_colour\"\n[water]\ntype = \"custom\"\nindex = 1.34\na = 0.1\nb = 0.4\n{phase}\n\
         [sea_colour]\n{sampling}\n[surface]\nkind = \"{}\"\n{MESH}{}",
        if wavy { "waves" } else { "flat" },
        if wavy { WAVES } else { "" }
    );
    let mut s = common::scene_with("sea_colour_reference_flat", &tables);
    s.sun.zenith = sun.to_radians();
    s.set_size(8, 6).unwrap();
    s
}

/// The GPU's second order against the reference's: (mean ratio − 1, per-pixel relative RMSE).
fn second_order_error(s: &Scene) -> (f64, f64) {
    let ctx = common::ctx_on(BackendChoice::Auto);
    let p = SeaColour::new(&ctx, s).unwrap();
    let with = p.render(&ctx, Scattering::Second, None).unwrap().spectral;
    let none = p.render(&ctx, Scattering::None, None).unwrap().spectral;
    let gpu: Vec<f64> = with.iter().zip(&none).map(|(a, b)| f64::from(a - b)).collect();
    let r = reference(s, &ReferenceOptions::default()).unwrap();
    let rf: Vec<f64> = r.double.iter().map(|&v| f64::from(v)).collect();
    assert_eq!(gpu.len(), rf.len());
    let (sg, sr): (f64, f64) = (gpu.iter().sum(), rf.iter().sum());
    assert!(sr > 0.0, "the reference scatters light twice");
    let d2: f64 = gpu.iter().zip(&rf).map(|(a, b)| (a - b).powi(2)).sum();
    let r2: f64 = rf.iter().map(|b| b * b).sum();
    (sg / sr - 1.0, (d2 / r2).sqrt())
}

/// The corrected method's second order within 2% of the reference's, in the mean and per
/// pixel, for every phase function, sun and surface of the matrix.
#[test]
fn corrected_second_order_is_within_2_percent_for_every_water() {
    let mut failures = Vec::new();
    for phase in PHASES {
        for sun in [0.0, 30.0, 60.0] {
            for wavy in [false, true] {
                let s = scene("corrected", phase, sun, wavy, PRESET_SAMPLING);
                let (mean, rmse) = second_order_error(&s);
                let case = format!(
                    "{}, sun {sun}°, {}",
                    phase.replace('\n', " "),
                    if wavy { "wavy" } else { "flat" }
                );
                eprintln!("{case}: mean {:+.2}%, RMSE {:.2}%", 100.0 * mean, 100.0 * rmse);
                if mean.abs() > 0.02 || rmse > 0.02 {
                    failures.push(format!("{case}: mean {:+.2}%, RMSE {:.2}%", 100.0 * mean, 100.0 * rmse));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "second order off by more than 2%:\n{}",
        failures.join("\n")
    );
}

/// The thesis method at its own level on the case (HG g 0.8, sun 30°, flat): its
/// per-pixel RMSE beyond the corrected method's 2% at both samplings, and its mean and RMSE
/// within a tenth over those measured ((mean, RMSE) = (+36.5%, 37.0%) at the presets' 4 × 8
/// directions, (−0.8%, 3.1%) at the defaults' 8 × 16), the mean's with 0.2% beside it.
#[test]
fn thesis_second_order_holds_its_measured_level() {
    let phase = "phase = \"hg\"\ng = 0.8";
    let cases = [(PRESET_SAMPLING, "presets' settings"), ("", "defaults")];
    let errors: Vec<(f64, f64)> = cases
        .iter()
        .map(|(sampling, what)| {
            let (mean, rmse) = second_order_error(&scene("thesis", phase, 30.0, false, sampling));
            eprintln!("thesis, {what}: mean {:+.2}%, RMSE {:.2}%", 100.0 * mean, 100.0 * rmse);
            (mean, rmse)
        })
        .collect();
    for (((mean, rmse), (_, what)), (m_mean, m_rmse)) in
        errors.into_iter().zip(cases).zip([(0.365, 0.370), (0.008, 0.031)])
    {
        assert!(
            rmse > 0.02 && mean.abs() < 1.1 * m_mean + 0.002 && rmse < 1.1 * m_rmse,
            "thesis method at the {what}: mean {:+.2}%, RMSE {:.2}% (measured {:+.1}%, {:.1}%)",
            100.0 * mean,
            100.0 * rmse,
            100.0 * m_mean,
            100.0 * m_rmse
        );
    }
}
