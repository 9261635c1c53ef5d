//! §3 over the range of the water's a and b, the floor and the plane spacing (issue 24), tier:
//! the GPU in the corrected method against the CPU reference. Every image finite, and the light scattered in the water
//! (single + second order) against the reference's, by its mean and its per-pixel relative
//! RMSE, at 8 × 6 pixels.
mod common;

use waterlight::gl::BackendChoice;
use waterlight::reference::sea_colour::{render as reference, ReferenceOptions};
use waterlight::scene::{Method, Scene};
use waterlight::sea_colour::{Scattering, SeaColour};

/// A preset's text with `edits` applied (a line as it is in the preset, its replacement), and
/// the `[surface.fft]` table dropped if `flat`.
fn preset(name: &str, edits: &[(&str, &str)], flat: bool) -> Scene {
    let mut text = waterlight::scene::presets::find(name).unwrap().toml.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{name} has no line {from:?}");
        text = text.replacen(from, to, 1);
    }
    if flat {
        let i = text.find("[surface.fft]").unwrap();
        let j = text[i + 1..].find("\n[").unwrap() + i + 1;
        text = format!("{}{}", &text[..i], &text[j..]).replacen("kind = \"fft\"", "kind = \"flat\"", 1);
    }
    let mut s = Scene::from_toml(&text, &format!("{name}-edited.toml")).unwrap();
    s.method = Method::Corrected;
    s
}

/// fig3a with custom water (a, b in m⁻¹; the Petzold phase function) and, if `flat`, a flat
/// sea (the waves' per-vertex sampling then out of the comparison).
fn custom(a: f32, b: f32, flat: bool) -> Scene {
    let water = format!("type = \"custom\"\na = {a}\nb = {b}");
    preset("fig3a", &[("type = \"jerlov\"\njerlov = \"IB\"", water.as_str())], flat)
}

struct Agreement {
    /// GPU mean / reference mean − 1 of the scattered light.
    mean: f64,
    /// Per-pixel relative RMSE of the scattered light.
    rmse: f64,
    /// The scene compared, at its size.
    scene: Scene,
    /// The scattered light per pixel and band: the GPU's and the reference's.
    gpu: Vec<f32>,
    reference: Vec<f32>,
}

impl Agreement {
    /// |mean| under `mean` and the per-pixel RMSE under `rmse`; else the scattered light's
    /// failure images under `test`/`what`.
    fn assert_within(&self, mean: f64, rmse: f64, test: &str, what: &str) {
        let folder: String = what
            .split(|c: char| !c.is_ascii_alphanumeric() && c != '.')
            .filter(|w| !w.is_empty())
            .collect::<Vec<_>>()
            .join("_");
        common::assert_images!(
            format!("{test}/{folder}"),
            common::spectra(&self.scene, &self.gpu, &self.reference),
            self.mean.abs() < mean && self.rmse < rmse,
            "{what}: mean {:+.4}, RMSE {:.4}",
            self.mean,
            self.rmse
        );
    }
}

/// GPU and reference at `w`×`h`: the whole image is finite (and refused by neither), and the
/// light scattered in the water (GPU: double − none) is compared with the reference's
/// single + double, over every pixel and band.
fn agreement(mut s: Scene, w: usize, h: usize) -> Agreement {
    s.set_size(w, h).unwrap();
    let ctx = common::ctx_on(BackendChoice::Auto);
    let p = SeaColour::new(&ctx, &s).unwrap();
    let full = p.render(&ctx, Scattering::Double, None).unwrap().spectral;
    let none = p.render(&ctx, Scattering::None, None).unwrap().spectral;
    assert!(full.iter().all(|v| v.is_finite()), "{}: a non-finite pixel", s.name);
    let r = reference(&s, &ReferenceOptions::default()).unwrap();
    let gpu: Vec<f64> = full.iter().zip(&none).map(|(a, b)| f64::from(a - b)).collect();
    let rf: Vec<f64> = r.single.iter().zip(&r.double).map(|(a, b)| f64::from(a + b)).collect();
    let (sg, sr): (f64, f64) = (gpu.iter().sum(), rf.iter().sum());
    assert!(sr > 0.0, "the reference scatters light");
    let d2: f64 = gpu.iter().zip(&rf).map(|(a, b)| (a - b).powi(2)).sum();
    let r2: f64 = rf.iter().map(|b| b * b).sum();
    let a = Agreement {
        mean: sg / sr - 1.0,
        rmse: (d2 / r2).sqrt(),
        gpu: gpu.iter().map(|&v| v as f32).collect(),
        reference: rf.iter().map(|&v| v as f32).collect(),
        scene: s,
    };
    eprintln!(
        "{}: spacing {:.4} m; scattered light: mean {:+.2}%, relative RMSE {:.2}%",
        a.scene.name,
        p.spacing(),
        100.0 * a.mean,
        100.0 * a.rmse
    );
    a
}

/// Up to b = 100 m⁻¹ and a = 100 m⁻¹ on a flat sea: the sample planes' spacing follows 1/c
/// (`sea_colour::maps::plane_spacing`), so each case is within 2% in the mean and 2.5% per
/// pixel, what the 4 × 8 direction grid leaves.
#[test]
fn flat_sea_holds_over_the_range_of_a_and_b() {
    for (a, b) in [
        (0.05, 0.5),
        (0.05, 2.0),
        (0.05, 10.0),
        (0.05, 100.0),
        (50.0, 0.5),
        (100.0, 100.0),
    ] {
        let r = agreement(custom(a, b, true), 8, 6);
        r.assert_within(
            0.02,
            0.025,
            "flat_sea_holds_over_the_range_of_a_and_b",
            &format!("a = {a}, b = {b}"),
        );
    }
}

/// fig3a's waves: the maps live on the surface grid's vertices and the image reads them
/// bilinearly between vertices; the reference's single scattering starts a trough's beams at
/// the surface. The second order runs high on a wavy sea, the more the more the water
/// scatters, so the limits grow with b: within 1.2% in the mean and 1.5% per pixel at
/// b = 0.5 m⁻¹, 1.5% and 2.1% at b = 2, 3% and 5% at b = 10.
#[test]
fn wavy_sea_stays_near_the_reference_as_scattering_grows() {
    for (b, mean, rmse) in [(0.5, 0.012, 0.015), (2.0, 0.015, 0.021), (10.0, 0.03, 0.05)] {
        let r = agreement(custom(0.05, b, false), 8, 6);
        r.assert_within(
            mean,
            rmse,
            "wavy_sea_stays_near_the_reference_as_scattering_grows",
            &format!("b = {b}"),
        );
    }
}

/// A floor under turbid water, the sample planes below it included: fig3b over a floor 5 m
/// down within 7.5% in the mean and per pixel (its second order runs high on its rough sea,
/// with or without the floor), fig3a in Jerlov 1C and 5C water over 5 m within 1% and 2%.
#[test]
fn a_floor_under_turbid_water_is_finite_and_matches_the_reference() {
    let test = "a_floor_under_turbid_water_is_finite_and_matches_the_reference";
    let floor = "kind = \"constant\"\ndepth = 5.0";
    let b = preset("fig3b", &[("kind = \"infinite\"", floor)], false);
    let r = agreement(b, 8, 6);
    r.assert_within(0.075, 0.075, test, "fig3b over a floor");
    for jerlov in ["1C", "5C"] {
        let water = format!("jerlov = \"{jerlov}\"");
        let s = preset(
            "fig3a",
            &[("jerlov = \"IB\"", water.as_str()), ("kind = \"infinite\"", floor)],
            false,
        );
        let r = agreement(s, 8, 6);
        r.assert_within(0.01, 0.02, test, &format!("{jerlov} over a floor"));
    }
}

/// sea_colour.spacing = 500 (in its documented range): the planes are refined to at most 0.1
/// optical depths apart, so this renders like fig3a: within 2% in the mean, 3% per pixel.
#[test]
fn a_coarse_plane_spacing_is_refined_to_the_water() {
    let s = preset("fig3a", &[("spacing = 2.0", "spacing = 500.0")], false);
    let r = agreement(s, 8, 6);
    r.assert_within(
        0.02,
        0.03,
        "a_coarse_plane_spacing_is_refined_to_the_water",
        "spacing 500",
    );
}
