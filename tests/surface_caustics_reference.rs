//! §5 seen from above, tier: the GPU against the CPU reference (ray + light tracing,
//! `reference::surface_caustics`). The small wavy scene's radiance, the caustic irradiance on
//! objects under the matched comparison (the close-up, fig12a, fig12b, a vertical plate), the
//! sliced lookup's own convergence, and the reflections of fig12b above the water.
mod common;

use waterlight::output::Image;
use waterlight::reference::surface_caustics as rsc;
use waterlight::scene::{Method, Override, Scene};
use waterlight::surface_caustics::SurfaceCaustics;

/// `tests/scenes/surface_caustics_wavy.toml` (the teapot on the floor 0.4 m deep under two
/// short waves, the camera above looking down at 45°) with the teapot at height `teapot_z`:
/// −0.4 submerged, −0.15 standing half out of the water.
fn wavy(teapot_z: f32) -> Scene {
    let mut s = common::scene_file("surface_caustics_wavy");
    s.objects[0].position.z = teapot_z;
    s
}

/// Per-pixel relative RMSE of `a` against `b` over the pixels with b > 0, of the band sums
/// (`nb` bands a pixel; luminance-like), and the bias Σ a / Σ b − 1 over those pixels.
fn band_sum_rel_rmse(a: &[f32], b: &[f32], nb: usize) -> (f32, f32) {
    let (mut se, mut sb, mut sa, mut n) = (0.0f64, 0.0f64, 0.0f64, 0usize);
    for (pa, pb) in a.chunks(nb).zip(b.chunks(nb)) {
        let (x, y): (f32, f32) = (pa.iter().sum(), pb.iter().sum());
        if y > 0.0 {
            se += ((x - y) / y).powi(2) as f64;
            sa += x as f64;
            sb += y as f64;
            n += 1;
        }
    }
    (((se / n as f64).sqrt()) as f32, (sa / sb - 1.0) as f32)
}

/// The reference's sampling for whole images: 10⁶ rays per m², the default radius, seed 1.
const IMAGE_REFERENCE: rsc::Settings = rsc::Settings {
    rays_per_m2: 1e6,
    radius: None,
    seed: 1,
};

/// `scene`'s spectral radiance from the GPU and from the reference ([`IMAGE_REFERENCE`]), the
/// reference seeing water or objects in every pixel.
fn vs_reference(scene: &Scene) -> (Vec<f32>, Vec<f32>) {
    let ctx = common::ctx();
    let gpu = SurfaceCaustics::new(&ctx, scene)
        .expect("pipeline")
        .render(&ctx)
        .expect("render");
    let r = rsc::render_with(scene, IMAGE_REFERENCE, false).expect("reference");
    let nb = scene.bands.len();
    let lit = r.spectral.chunks(nb).filter(|p| p.iter().sum::<f32>() > 0.0).count();
    assert!(
        lit == r.spectral.len() / nb,
        "the reference sees water or objects everywhere"
    );
    (gpu.spectral, r.spectral)
}

/// The wavy scene with the teapot at `teapot_z` against ray + light tracing: the mean radiance
/// within 1%, the per-pixel relative RMSE of the band sums under `limit`.
fn teapot_matches_the_reference(test: &str, teapot_z: f32, limit: f32) {
    let scene = wavy(teapot_z);
    let (gpu, r) = vs_reference(&scene);
    let (rmse, bias) = band_sum_rel_rmse(&gpu, &r, scene.bands.len());
    eprintln!("{test}: per-pixel relative RMSE {rmse}, mean bias {bias}");
    let images = || common::spectra(&scene, &gpu, &r);
    common::assert_images!(test, images(), bias.abs() < 0.01, "mean differs by {bias}");
    common::assert_images!(test, images(), rmse < limit, "per-pixel relative RMSE {rmse}");
}

/// The submerged teapot through the waves: per pixel within 7%, what the sliced refraction
/// mapping leaves (see [`caustic_irradiance_matched_comparison`]).
#[test]
fn submerged_teapot_matches_the_reference() {
    teapot_matches_the_reference("submerged_teapot_matches_the_reference", -0.4, 0.07);
}

/// The teapot half out of the water: direct view, reflection, shadow on the water; per pixel
/// within 9%.
#[test]
fn emerging_teapot_matches_the_reference() {
    teapot_matches_the_reference("emerging_teapot_matches_the_reference", -0.15, 0.09);
}

/// Sub-pixels per output pixel along each axis in the close-up's matched comparison.
const SS: usize = 4;

/// The close-up of the submerged teapot for the matched comparison of the caustic irradiance
/// ([`rsc::matched_error`]'s method): [`wavy`]'s teapot 0.4 m deep with `planes` slabs of
/// `spacing` metres, seen with a 14° field of view at 48 × 36 pixels (each ~8 mm on the
/// teapot), rendered [`SS`] × [`SS`] times finer (192 × 144).
fn closeup(planes: usize, spacing: f32) -> Scene {
    let mut s = wavy(-0.4);
    s.surface_caustics.planes = planes;
    s.surface_caustics.spacing = spacing;
    s.camera.projection = waterlight::scene::Projection::Perspective {
        fov_y: 14f32.to_radians(),
    };
    s.camera.look_at.z = -0.28;
    s.set_size(48 * SS, 36 * SS).expect("size");
    s
}

/// The reference for the matched comparison: `MatchedSettings`'s (1.6·10⁷ rays per m² where
/// light reaches the teapot, r = 2.5 mm) with seed `seed`.
fn matched_reference(seed: u64) -> rsc::Settings {
    rsc::Settings {
        seed,
        ..rsc::MatchedSettings::default().reference
    }
}

/// The GPU's caustic irradiance on the objects under the water, per pixel, from two renders
/// differing only in the objects' albedo (ρ, ρ/2), read with `view`'s exact paths.
fn gpu_irradiance(scene: &Scene, view: &rsc::CausticView) -> Vec<f32> {
    let ctx = common::ctx();
    let render = |s: &Scene| {
        SurfaceCaustics::new(&ctx, s)
            .expect("pipeline")
            .render(&ctx)
            .expect("render")
            .spectral
    };
    let full = render(scene);
    let dim = rsc::dimmed_below_water(scene, 0.5);
    view.gpu_irradiance(&full, &render(&dim), 0.5)
}

/// The close-up's caustic irradiance per sub-pixel (W m⁻² nm⁻¹ per band, 0 where a pixel does
/// not see only the teapot): the GPU's, the exact reference's, and the reference read where
/// the sliced lookup reads it.
struct Irradiance {
    scene: Scene,
    gpu: Vec<f32>,
    exact: Vec<f32>,
    sliced: Vec<f32>,
}

impl Irradiance {
    fn gpu_vs_exact(&self) -> (Image, Image) {
        common::spectra(&self.scene, &self.gpu, &self.exact)
    }

    fn gpu_vs_sliced(&self) -> (Image, Image) {
        common::spectra(&self.scene, &self.gpu, &self.sliced)
    }

    fn sliced_vs_exact(&self) -> (Image, Image) {
        common::spectra(&self.scene, &self.sliced, &self.exact)
    }
}

/// (GPU vs the exact reference, GPU vs the reference read where the sliced lookup reads it,
/// that sliced lookup vs exact): the caustic irradiance box-filtered over 4 × 4 sub-pixels. The
/// lookup is emulated as the GPU has it: images projected along the mean refracted view, the
/// cracks at the planes bridged from the lower half of the slab above (`Lookup::ObliqueBridged`).
fn matched_errors(scene: &Scene) -> (rsc::Compared, rsc::Compared, rsc::Compared, Irradiance) {
    let view =
        rsc::caustic_view_with(scene, matched_reference(1), None, rsc::Lookup::ObliqueBridged).expect("reference");
    let e = gpu_irradiance(scene, &view);
    let keep = |i: usize| view.valid(i);
    let compared = (
        rsc::box_compare(&view, &e, &view.irradiance, SS, &keep),
        rsc::box_compare(&view, &e, &view.sliced, SS, &keep),
        rsc::box_compare(&view, &view.sliced, &view.irradiance, SS, &keep),
    );
    let irradiance = Irradiance {
        scene: scene.clone(),
        gpu: e,
        exact: view.irradiance,
        sliced: view.sliced,
    };
    (compared.0, compared.1, compared.2, irradiance)
}

/// The caustic irradiance on the submerged teapot seen close up (8 slabs × 5 cm), GPU against
/// the reference under the matched comparison: the normalised RMSE of the band sums over the
/// output pixels that see only the teapot (over 200), box-filtered over 4 × 4 sub-pixels,
/// three ways. The GPU against the reference read where its sliced lookup reads it (images
/// projected along the view, the cracks bridged) within 6% and 3% in the mean: what the GPU
/// adds to its approximation (the caustic taken from the planes, the volumes' linear
/// interpolation, texels, the shadow map). That lookup against the exact reference within 8%:
/// the sliced approximation's own error. The GPU against exact within 9% and 3% in the mean.
#[test]
fn caustic_irradiance_matched_comparison() {
    let (exact, sliced, lookup, irr) = matched_errors(&closeup(8, 0.05));
    eprintln!(
        "matched: GPU vs exact {:.4} (bias {:.4}, {} px), GPU vs sliced lookup {:.4} (bias {:.4}), lookup vs exact {:.4}",
        exact.nrmse, exact.bias, exact.pixels, sliced.nrmse, sliced.bias, lookup.nrmse
    );
    let test = "caustic_irradiance_matched_comparison";
    assert!(exact.pixels > 200, "{} pixels see only the teapot", exact.pixels);
    common::assert_images!(
        format!("{test}/gpu_vs_sliced"),
        irr.gpu_vs_sliced(),
        sliced.nrmse < 0.06,
        "GPU vs its lookup emulated on the CPU: {}",
        sliced.nrmse
    );
    common::assert_images!(
        format!("{test}/gpu_vs_sliced"),
        irr.gpu_vs_sliced(),
        sliced.bias.abs() < 0.03,
        "GPU vs its lookup: bias {}",
        sliced.bias
    );
    common::assert_images!(
        format!("{test}/gpu_vs_exact"),
        irr.gpu_vs_exact(),
        exact.nrmse < 0.09,
        "GPU vs exact: {}",
        exact.nrmse
    );
    common::assert_images!(
        format!("{test}/gpu_vs_exact"),
        irr.gpu_vs_exact(),
        exact.bias.abs() < 0.03,
        "GPU vs exact: bias {}",
        exact.bias
    );
    common::assert_images!(
        format!("{test}/sliced_vs_exact"),
        irr.sliced_vs_exact(),
        lookup.nrmse < 0.08,
        "the lookup vs exact: {}",
        lookup.nrmse
    );
}

/// The matched error against the number of slabs (the teapot 0.4 m deep, the same 0.4 m cut
/// into 2 × 20 cm, 8 × 5 cm and 32 × 1.25 cm): with the images projected along the refracted
/// view the GPU's error against exact falls by a fifth or more with each step, to under 5% at
/// 32 slabs, and at each the GPU follows its CPU-emulated lookup within 7%.
#[test]
fn caustic_error_falls_with_more_planes() {
    let test = "caustic_error_falls_with_more_planes";
    let mut e = Vec::new();
    let mut irr = Vec::new();
    for (planes, spacing) in [(2, 0.2), (8, 0.05), (32, 0.0125)] {
        let (exact, sliced, _, i) = matched_errors(&closeup(planes, spacing));
        eprintln!(
            "{planes} slabs: GPU vs exact {:.4}, GPU vs its lookup {:.4}",
            exact.nrmse, sliced.nrmse
        );
        common::assert_images!(
            format!("{test}/{planes}_slabs_gpu_vs_sliced"),
            i.gpu_vs_sliced(),
            sliced.nrmse < 0.07,
            "{planes} slabs: GPU vs its lookup {}",
            sliced.nrmse
        );
        e.push(exact.nrmse);
        irr.push(i);
    }
    common::assert_images!(
        format!("{test}/8_slabs_gpu_vs_exact"),
        irr[1].gpu_vs_exact(),
        e[1] < 0.8 * e[0],
        "8 slabs {} vs 2 slabs {}",
        e[1],
        e[0]
    );
    common::assert_images!(
        format!("{test}/32_slabs_gpu_vs_exact"),
        irr[2].gpu_vs_exact(),
        e[2] < 0.8 * e[1],
        "32 slabs {} vs 8 slabs {}",
        e[2],
        e[1]
    );
    common::assert_images!(
        format!("{test}/32_slabs_gpu_vs_exact"),
        irr[2].gpu_vs_exact(),
        e[2] < 0.05,
        "32 slabs: {}",
        e[2]
    );
}

/// The sliced approximation alone (the CPU's exact geometry and light, only the refraction
/// mapping's choice of the point), the close-up at 2, 8, 32 and 128 slabs over the same 0.4 m.
/// Projected straight down (the thesis's lookup), a steep face turned to the eye is a thin ring
/// in its slab's image: a ray crossing the mid-plane beside it, or crossing a face just under a
/// sample plane (the face lies in the slab above at the next crossing, in the slab below at
/// this one: a crack), falls through the object to the shadowed floor or the inside of its
/// bottom, on a share of the pixels that does not shrink with the spacing, so the error stalls.
/// Projected along the view (the GPU's), a ray along the projection meets in its slab's image
/// exactly the point it meets, and the error falls with the spacing, down to what rays spread
/// about the mean direction leave. Asserted: along the view the error falls by 30% or more with
/// each step, to under 4% at 32 slabs; straight down it is over 3 times that at 8 slabs and
/// over 10% at 128; bridging the cracks takes 30% or more off it at 128.
#[test]
fn sliced_lookup_converges_when_projected_along_the_view() {
    let err = |planes: usize, lookup: rsc::Lookup| {
        let s = closeup(planes, 0.4 / planes as f32);
        let v = rsc::caustic_view_with(&s, matched_reference(1), None, lookup).expect("reference");
        rsc::box_compare(&v, &v.sliced, &v.irradiance, SS, &|i| v.valid(i)).nrmse
    };
    let oblique: Vec<f32> = [2, 8, 32].iter().map(|&p| err(p, rsc::Lookup::Oblique)).collect();
    let (down8, down128) = (err(8, rsc::Lookup::Gpu), err(128, rsc::Lookup::Gpu));
    let bridged128 = err(128, rsc::Lookup::Bridged);
    eprintln!(
        "projected along the view, 2/8/32 slabs: {oblique:?}; straight down at 8, 128: {down8}, {down128}; bridged at 128: {bridged128}"
    );
    for k in 1..oblique.len() {
        assert!(oblique[k] < 0.7 * oblique[k - 1], "along the view: {oblique:?}");
    }
    assert!(oblique[2] < 0.04, "along the view at 32 slabs: {}", oblique[2]);
    assert!(
        down8 > 3.0 * oblique[1],
        "straight down at 8 slabs {down8} vs along the view {}",
        oblique[1]
    );
    assert!(down128 > 0.10, "straight down stalls: {down128} at 128 slabs");
    assert!(
        bridged128 < 0.7 * down128,
        "the cracks: bridged {bridged128} vs {down128} at 128 slabs"
    );
}

/// [`rsc::matched_error`] of §5 with the default settings, and the GPU's two renders for the
/// failure images.
struct MatchedRun {
    m: rsc::Matched,
    /// The scene as rendered, `supersample` × `supersample` times finer.
    fine: Scene,
    /// The GPU's spectral radiance of `fine`, the objects' albedo as given.
    full: Vec<f32>,
    /// The same with the albedo under the water dimmed.
    dim: Vec<f32>,
}

impl MatchedRun {
    fn new(scene: &Scene) -> MatchedRun {
        let ctx = common::ctx();
        let mut renders: Vec<(Scene, Vec<f32>)> = Vec::new();
        let m = rsc::matched_error(scene, rsc::MatchedSettings::default(), &mut |s| {
            let v = SurfaceCaustics::new(&ctx, s)?.render(&ctx)?.spectral;
            renders.push((s.clone(), v.clone()));
            Ok(v)
        })
        .expect("matched error");
        let mut renders = renders.into_iter();
        let (fine, full) = renders.next().expect("the first render");
        let (_, dim) = renders.next().expect("the dimmed render");
        MatchedRun { m, fine, full, dim }
    }

    /// The caustic irradiance on the objects under the water per sub-pixel, GPU and reference
    /// (the reference traced again: for a failure only).
    fn caustic_images(&self) -> (Image, Image) {
        let set = rsc::MatchedSettings::default();
        let view = rsc::caustic_view(&self.fine, set.reference, None).expect("reference");
        let e = view.gpu_irradiance(&self.full, &self.dim, set.albedo_ratio);
        common::spectra(&self.fine, &e, &view.irradiance)
    }

    /// The radiance per sub-pixel, GPU and reference (traced again: for a failure only).
    fn radiance_images(&self) -> (Image, Image) {
        let set = rsc::MatchedSettings::default();
        let r = rsc::render_with(&self.fine, set.image_reference, false).expect("reference");
        common::spectra(&self.fine, &self.full, &r.spectral)
    }
}

/// fig12a at 160 × 120 (each pixel rendered 8 × 8, 1280 × 960) at time `t` with `planes` slabs
/// over the same 0.4 m: the matched comparison of `reference::surface_caustics::matched_error`
/// (what the benchmark prints).
fn fig12a_matched(t: f32, planes: usize) -> MatchedRun {
    let mut scene = Scene::load("fig12a").expect("preset");
    scene.set_size(160, 120).expect("size");
    scene.surface.time = t;
    let depth = scene.surface_caustics.planes as f32 * scene.surface_caustics.spacing;
    scene.surface_caustics.planes = planes;
    scene.surface_caustics.spacing = depth / planes as f32;
    waterlight::surface_caustics::animate::at_time(&mut scene).expect("frame");
    let run = MatchedRun::new(&scene);
    let m = &run.m;
    eprintln!(
        "fig12a at {t} s, {planes} slabs: caustic {:.4} (bias {:.4}, {} px), image {:.4}, without glints {:.4} ({} glint px); by kind {:?}",
        m.caustic.nrmse, m.caustic.bias, m.caustic.pixels, m.image_nrmse, m.image_nrmse_no_glints, m.glint_pixels, m.image_by_kind
    );
    run
}

/// fig12a's still (1.5 s, half a second after the drop, the ripples at their strongest) with
/// the preset's 16 slabs × 2.5 cm under the matched comparison: the caustic irradiance on the
/// teapot (over 60 pixels) within 14% (bias 9%), the radiance without the glint pixels (under
/// 400) within 16%. The caustic error here is a few pixels on the lid's knob: focused light
/// near a sample plane lands on the knob's steep faces, which the slab's plane patterns light
/// along the whole face, the sliced approximation's weakness the thesis's method has
/// ([`fig12a_calm_frame_is_within_three_percent`] for the frames after). The limits guard the
/// present pipeline.
#[test]
fn fig12a_matched_error() {
    let test = "fig12a_matched_error";
    let run = fig12a_matched(1.5, 16);
    let m = &run.m;
    assert!(m.caustic.pixels > 60, "{} pixels", m.caustic.pixels);
    common::assert_images!(
        format!("{test}/caustic"),
        run.caustic_images(),
        m.caustic.nrmse < 0.14,
        "caustic irradiance: {}",
        m.caustic.nrmse
    );
    common::assert_images!(
        format!("{test}/caustic"),
        run.caustic_images(),
        m.caustic.bias.abs() < 0.09,
        "caustic bias: {}",
        m.caustic.bias
    );
    common::assert_images!(
        format!("{test}/radiance"),
        run.radiance_images(),
        m.image_nrmse_no_glints < 0.16,
        "radiance without glints: {}",
        m.image_nrmse_no_glints
    );
    assert!(m.glint_pixels < 400, "{} glint pixels", m.glint_pixels);
}

/// fig12a two seconds on (3.5 s: the teapot at rest, the ripples spread and calmer): the
/// caustic irradiance on the teapot (over 100 pixels) within 3% (bias 1.5%) with the preset's
/// 16 slabs × 2.5 cm, within 4% with 8 × 5 cm.
#[test]
fn fig12a_calm_frame_is_within_three_percent() {
    let test = "fig12a_calm_frame_is_within_three_percent";
    let preset = fig12a_matched(3.5, 16);
    let coarser = fig12a_matched(3.5, 8);
    let (p, c) = (&preset.m.caustic, &coarser.m.caustic);
    assert!(p.pixels > 100, "{} pixels", p.pixels);
    common::assert_images!(
        format!("{test}/16_slabs"),
        preset.caustic_images(),
        p.nrmse < 0.03,
        "16 slabs: {}",
        p.nrmse
    );
    common::assert_images!(
        format!("{test}/16_slabs"),
        preset.caustic_images(),
        p.bias.abs() < 0.015,
        "16 slabs: bias {}",
        p.bias
    );
    common::assert_images!(
        format!("{test}/8_slabs"),
        coarser.caustic_images(),
        c.nrmse < 0.04,
        "8 slabs: {}",
        c.nrmse
    );
}

/// fig12b's waves and view, the statue removed and the floor 30 m down (its light all but
/// absorbed): what is left is the reflection mapping of the sky on the waves, the sun's
/// reflection, and the flat sea beyond the mesh to the horizon with the sky above it. Both
/// sides see the same mesh, normals and sky, so they agree closely: per-pixel relative RMSE of
/// the band sums < 2e-3 at 160 × 120, and no pixel black on either side.
#[test]
fn waves_and_the_sea_beyond_the_mesh_match_the_reference() {
    let test = "waves_and_the_sea_beyond_the_mesh_match_the_reference";
    let mut scene = Scene::load("fig12b").unwrap();
    scene.objects.clear();
    if let waterlight::scene::Bottom::Constant { depth, .. } = &mut scene.bottom {
        *depth = 30.0;
    } else {
        panic!("fig12b's floor changed");
    }
    scene.set_size(160, 120).unwrap();
    let c = common::ctx();
    let gpu = SurfaceCaustics::new(&c, &scene).unwrap().render(&c).unwrap();
    let (_, r) = rsc::render(&scene, false).unwrap();
    let nb = scene.bands.len();
    let images = || common::spectra(&scene, &gpu.spectral, &r);
    let (e, _) = band_sum_rel_rmse(&gpu.spectral, &r, nb);
    common::assert_images!(test, images(), e < 2e-3, "relative RMSE {e}");
    // Sky above the horizon, water under it: no pixel is black (the sea beyond the far plane,
    // just under the horizon, included).
    let row_dark = |v: &[f32], y: usize| {
        (0..160)
            .filter(|&x| v[(y * 160 + x) * nb..][..nb].iter().all(|&l| l <= 0.0))
            .count()
    };
    for y in 0..120 {
        let (dark_r, dark_gpu) = (row_dark(&r, y), row_dark(&gpu.spectral, y));
        common::assert_images!(
            test,
            images(),
            dark_r == 0,
            "reference row {y} has {dark_r} black pixels"
        );
        common::assert_images!(test, images(), dark_gpu == 0, "GPU row {y} has {dark_gpu} black pixels");
    }
}

/// fig12b's statue under the water (its legs and base, 0.6 m down, seen through the waves in
/// front of it): the caustic irradiance under the matched comparison at 160 × 120 (8 × 8
/// sub-pixels; over 60 pixels) within 7% (bias 3%) by both methods (the owner's accepted level
/// of the thesis method, issue #18 §2: measured 5.06%, bias +0.9%, the same in both: the
/// methods differ in §5 only in the reflective caustics); the radiance within 6% by the
/// corrected method, and by the thesis's at its measured level, 0.234 (held under 0.25): nearly
/// every one of those pixels also reflects the statue's upper part, whose reflective caustics
/// the thesis's interpolation through the reflected sub-volumes makes speckled
/// ([`THESIS_ABOVE_WATER`]). The second render dims only the part under the water
/// (`dimmed_below_water`), so that the reflection stays the same in both and is not read as
/// caustic light.
#[test]
fn fig12b_submerged_statue_caustics_match_the_reference() {
    for (method, radiance_limit) in [(Method::Corrected, 0.06), (Method::Thesis, 0.25)] {
        let test = format!("fig12b_submerged_statue_caustics_match_the_reference/{method}");
        let set = Override::parse(&format!("method={method}")).unwrap();
        let mut scene = Scene::load_with("fig12b", &[set]).unwrap().scene;
        scene.set_size(160, 120).expect("size");
        let run = MatchedRun::new(&scene);
        let m = &run.m;
        eprintln!(
            "fig12b submerged ({method}): caustic {:.4} (bias {:.4}, {} px), radiance without glints {:.4}",
            m.caustic.nrmse, m.caustic.bias, m.caustic.pixels, m.image_nrmse_no_glints
        );
        assert!(m.caustic.pixels > 60, "{} pixels", m.caustic.pixels);
        common::assert_images!(
            format!("{test}/caustic"),
            run.caustic_images(),
            m.caustic.nrmse < 0.07,
            "caustic irradiance: {}",
            m.caustic.nrmse
        );
        common::assert_images!(
            format!("{test}/caustic"),
            run.caustic_images(),
            m.caustic.bias.abs() < 0.03,
            "caustic bias: {}",
            m.caustic.bias
        );
        common::assert_images!(
            format!("{test}/radiance"),
            run.radiance_images(),
            m.image_nrmse_no_glints < radiance_limit,
            "radiance: {}",
            m.image_nrmse_no_glints
        );
    }
}

/// fig12b's statue where the camera sees it directly above the water, against ray + light
/// tracing: direct sun (shadow map), sky, and the reflective caustics (§5.2: the reflected
/// volumes with §4.2's stencil passes and its irradiance inside a sub-volume, by the method;
/// the reference traces the reflected sun rays and estimates their density on the statue).
/// Over the pixels that see the statue above the water (over 1000, at 160 × 120, 10⁶ rays per
/// m²): by the corrected method (the cross-section at the point's height) per-pixel relative
/// RMSE of the band sums < 0.16, means within 2.5%; by the thesis's (the corner intensities
/// interpolated through the reflected sub-volumes, 5 × 0.3 m) held at its measured level
/// ([`THESIS_ABOVE_WATER`]).
#[test]
fn fig12b_statue_above_water_matches_the_reference() {
    let (rmse, bias) = statue_above_water(
        "fig12b_statue_above_water_matches_the_reference",
        Method::Corrected,
        (0.16, 0.025),
    );
    eprintln!("corrected: relative RMSE {rmse}, bias {bias}");
    let (rmse, bias) = statue_above_water(
        "fig12b_statue_above_water_matches_the_reference/thesis",
        Method::Thesis,
        THESIS_ABOVE_WATER,
    );
    eprintln!("thesis: relative RMSE {rmse}, bias {bias}");
}

/// The thesis method's (per-pixel relative RMSE, |mean bias|) limits on fig12b's statue above
/// the water, its measured level: 0.781 and +0.053 (the corrected method 0.130, −0.001). Where
/// the reflected light focuses inside a 0.3 m slab, one level's cross-section is tiny (its
/// intensity up to the clamp's 1000×) and the interpolation spreads that over the slab's depth:
/// bright specks on the chest.
const THESIS_ABOVE_WATER: (f32, f32) = (0.80, 0.06);

/// fig12b's statue above the water by `method` ([`fig12b_statue_above_water_matches_the_reference`]):
/// (per-pixel relative RMSE of the band sums, mean bias), asserted under `limits`.
fn statue_above_water(test: &str, method: Method, limits: (f32, f32)) -> (f32, f32) {
    let set = Override::parse(&format!("method={method}")).unwrap();
    let mut scene = Scene::load_with("fig12b", &[set]).unwrap().scene;
    scene.set_size(160, 120).unwrap();
    let c = common::ctx();
    let gpu = SurfaceCaustics::new(&c, &scene).unwrap().render(&c).unwrap();
    let r = rsc::render_with(&scene, IMAGE_REFERENCE, false).unwrap();
    let nb = scene.bands.len();
    let keep = |v: &[f32]| -> Vec<f32> {
        v.chunks(nb)
            .zip(&r.kind)
            .filter(|(_, k)| **k == rsc::PixelKind::ObjectAbove)
            .flat_map(|(p, _)| p.to_vec())
            .collect()
    };
    let (g, rr) = (keep(&gpu.spectral), keep(&r.spectral));
    let (rmse, bias) = band_sum_rel_rmse(&g, &rr, nb);
    eprintln!(
        "fig12b statue above water ({method}): {} px, per-pixel relative RMSE {rmse}, mean bias {bias}",
        g.len() / nb
    );
    let images = || common::spectra(&scene, &gpu.spectral, &r.spectral);
    assert!(g.len() / nb > 1000, "{} pixels", g.len() / nb);
    common::assert_images!(test, images(), bias.abs() < limits.1, "mean differs by {bias}");
    common::assert_images!(test, images(), rmse < limits.0, "per-pixel relative RMSE {rmse}");
    (rmse, bias)
}

/// A vertical plate (`tests/scenes/vertical_plate.obj`, 0.6 m wide) standing in fig12b's
/// water from the floor 0.6 m down to 0.3 m above it, facing the camera and the low sun: its
/// caustic irradiance under the matched comparison (over 80 pixels) within 2% (bias 1%). A face reaching down from above the water has submerged vertices only at its
/// lower end: the reference launches its rays where the waterline crossings trace back to
/// along the refracted sun as well as the submerged vertices.
#[test]
fn vertical_plate_through_the_surface_matches_the_reference() {
    let test = "vertical_plate_through_the_surface_matches_the_reference";
    let obj = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/vertical_plate.obj");
    let mut scene = Scene::load("fig12b").expect("preset");
    scene.objects[0].model = obj.display().to_string();
    scene.objects[0].scale = 1.0;
    scene.objects[0].position = glam::Vec3::new(0.0, 0.6, 0.0);
    scene.set_size(160, 120).expect("size");
    let run = MatchedRun::new(&scene);
    let m = &run.m;
    eprintln!(
        "vertical plate: caustic {:.4} (bias {:.4}, {} px)",
        m.caustic.nrmse, m.caustic.bias, m.caustic.pixels
    );
    assert!(m.caustic.pixels > 80, "{} pixels", m.caustic.pixels);
    common::assert_images!(
        test,
        run.caustic_images(),
        m.caustic.nrmse < 0.02,
        "caustic irradiance: {}",
        m.caustic.nrmse
    );
    common::assert_images!(
        test,
        run.caustic_images(),
        m.caustic.bias.abs() < 0.01,
        "caustic bias: {}",
        m.caustic.bias
    );
}
