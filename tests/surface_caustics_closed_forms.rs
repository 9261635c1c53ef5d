//! §5 seen from above, tier: closed forms and exact properties. The flat floor under a flat
//! surface against its closed form, the caustic's continuity across a sample plane, the
//! overlapped frame equal to the profiled one, and atlases past the texture limit refused.
mod common;

use waterlight::optics::interface::fresnel_reflectance;
use waterlight::scene::{Bottom, Method, Scene};
use waterlight::surface_caustics::model::Band;
use waterlight::surface_caustics::SurfaceCaustics;

/// The flat-water closed form seen straight down: L = (1 − R(0))/n² × (L_floor e^{−c d} + L_w (1 − e^{−c d})),
/// L_floor = ρ/π E0 cos θs T(θs) e^{−c d / cos θt} (no sky: no ambient, L_w = 0).
fn closed_form(scene: &Scene, band: &Band, depth: f32) -> f32 {
    let n = band.under.n;
    let th = scene.sun.zenith;
    let cos_t = (1.0 - (th.sin() / n).powi(2)).sqrt();
    let c = band.under.c;
    let e = band.under.e_sun * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, n)) * (-c * depth / cos_t).exp();
    let floor = 0.5 / std::f32::consts::PI * e;
    (1.0 - fresnel_reflectance(1.0, 1.0, n)) / (n * n) * floor * (-c * depth).exp()
}

/// `tests/scenes/surface_caustics_flat.toml` (a flat floor 0.5 m deep seen straight down)
/// against [`closed_form`], every pixel and band within 0.2%.
#[test]
fn flat_floor_matches_the_closed_form() {
    flat_floor_matches_with_planes(None);
}

/// The floor's light does not depend on where the sample planes lie: planes reaching below the
/// floor (7 × 0.09 m over a 0.5 m floor: the floor cut between two planes), and planes whose
/// depth only rounds to the floor's (6 × 0.083333 m).
#[test]
fn flat_floor_matches_the_closed_form_whatever_the_planes() {
    flat_floor_matches_with_planes(Some((7, 0.09)));
    flat_floor_matches_with_planes(Some((6, 0.083333)));
}

fn flat_floor_matches_with_planes(planes: Option<(usize, f32)>) {
    let ctx = common::ctx();
    let mut scene = common::scene_file("surface_caustics_flat");
    if let Some((n, spacing)) = planes {
        scene.surface_caustics.planes = n;
        scene.surface_caustics.spacing = spacing;
    }
    let light = waterlight::scene::lighting::Lighting::new(&scene);
    let bands = Band::all(&scene, &light);
    let p = SurfaceCaustics::new(&ctx, &scene).expect("pipeline");
    let out = p.render(&ctx).expect("render");
    let nb = bands.len();
    for (b, band) in bands.iter().enumerate() {
        let want = closed_form(&scene, band, 0.5);
        assert!(want > 0.0);
        for px in 0..out.spectral.len() / nb {
            let got = out.spectral[px * nb + b];
            assert!(
                (got - want).abs() <= 2e-3 * want,
                "planes {planes:?}, band {b} pixel {px}: {got} vs closed form {want}"
            );
        }
    }
}

/// `tests/scenes/surface_caustics_plate.toml`: the horizontal plate `depth` deep.
fn plate(depth: f32) -> Scene {
    let mut s = common::scene_file("surface_caustics_plate");
    s.objects[0].position.z = -depth;
    s
}

/// The caustic on an object is continuous across a sample plane: each slab's caustic is its two
/// planes' interpolated in depth, so a plate 1 mm above the plane at 0.25 m (slab 4, its lower
/// plane) and 1 mm below it (slab 5, its upper plane) show the same pattern, while the pattern
/// itself changes with depth (the plate at 0.225 m, mid-slab). Asserted on the radiance summed
/// over 4 × 4 pixel blocks: across the plane a relative RMSE under 2% and under a quarter of the
/// change with depth, which is over 5%.
#[test]
fn caustic_is_continuous_across_a_sample_plane() {
    let ctx = common::ctx();
    let render = |depth: f32| {
        SurfaceCaustics::new(&ctx, &plate(depth))
            .expect("pipeline")
            .render(&ctx)
            .expect("render")
            .spectral
    };
    let (above, below, mid) = (render(0.249), render(0.251), render(0.225));
    // Band sums box-filtered over 4 × 4 pixels.
    let boxed = |a: &[f32]| -> Vec<f32> {
        let mut o = vec![0.0f32; 32 * 32];
        for (i, px) in a.chunks(4).enumerate() {
            let (x, y) = (i % 128, i / 128);
            o[(y / 4) * 32 + x / 4] += px.iter().sum::<f32>();
        }
        o
    };
    let diff = |a: &[f32], b: &[f32]| {
        let (a, b) = (boxed(a), boxed(b));
        let se: f32 = a.iter().zip(&b).map(|(x, y)| ((x - y) / y).powi(2)).sum();
        (se / a.len() as f32).sqrt()
    };
    let (across, depthwise) = (diff(&above, &below), diff(&above, &mid));
    eprintln!("plate 1 mm either side of a sample plane: {across:.4}; 0.249 m vs 0.225 m: {depthwise:.4}");
    let scene = plate(0.249);
    let test = "caustic_is_continuous_across_a_sample_plane";
    common::assert_images!(
        format!("{test}/0.249_vs_0.225"),
        common::spectra(&scene, &mid, &above),
        depthwise > 0.05,
        "the pattern changes with depth: {depthwise}"
    );
    common::assert_images!(
        format!("{test}/0.251_vs_0.249"),
        common::spectra(&scene, &below, &above),
        across < 0.02,
        "across the plane: {across}"
    );
    common::assert_images!(
        format!("{test}/0.251_vs_0.249"),
        common::spectra(&scene, &below, &above),
        across < 0.25 * depthwise,
        "across {across} vs with depth {depthwise}"
    );
}

/// A frame rendered as `render` runs it (the CPU work — volumes, culling, the reflected
/// sub-volumes' arrays — on a second thread while the GL renders, no wait between passes) is
/// bit for bit the profiled frame (each pass waited for and timed, the CPU work in line), on
/// fig12b, which has both overlaps (its statue takes reflective caustics); only the profiled
/// frame carries pass times.
#[test]
fn overlapped_frame_equals_the_profiled_frame() {
    let mut scene = Scene::load("fig12b").unwrap();
    scene.set_size(160, 120).unwrap();
    let c = common::ctx();
    let p = SurfaceCaustics::new(&c, &scene).unwrap();
    c.set_profiling(true);
    let (profiled, stats) = p.render_detail(&c).unwrap();
    c.set_profiling(false);
    let (overlapped, _) = p.render_detail(&c).unwrap();
    assert!(stats.reflected_batches > 0, "{stats:?}");
    assert!(profiled.spectral.iter().any(|&v| v > 0.0));
    common::assert_images!(
        "overlapped_frame_equals_the_profiled_frame",
        common::spectra(&scene, &overlapped.spectral, &profiled.spectral),
        profiled.spectral == overlapped.spectral,
        "overlapped frame differs from the profiled one"
    );
    let names: Vec<&str> = profiled.timings.iter().map(|t| t.name.as_str()).collect();
    for n in [
        "illumination volumes, culling, batching (CPU)",
        "reflected sub-volume arrays (CPU)",
        "reflective caustics",
        "view",
    ] {
        assert!(names.contains(&n), "{n} not in {names:?}");
    }
    assert!(overlapped.timings.is_empty(), "{:?}", overlapped.timings);
}

/// The atlases stack a tile per sample plane (and per reflection slab) vertically: a scene
/// whose tiles cannot fit GL_MAX_TEXTURE_SIZE is refused with the keys to change, before any
/// GL object is made.
#[test]
fn atlases_past_the_texture_limit_are_refused() {
    let mut scene = Scene::load("fig12a").expect("preset");
    let ctx = common::ctx();
    let max = ctx.info().max_texture_size as usize;
    scene.surface_caustics.slice_size = 4096;
    scene.surface_caustics.planes = max / 4096; // (planes + 1) × 4096 > max
    let err = SurfaceCaustics::new(&ctx, &scene).err().expect("refused").to_string();
    assert!(
        err.contains("(planes + 1) × slice_size") && err.contains("GL_MAX_TEXTURE_SIZE"),
        "{err}"
    );
    scene.surface_caustics.planes = 2;
    scene.surface_caustics.reflection_planes = max / 4096 + 1;
    let err = SurfaceCaustics::new(&ctx, &scene).err().expect("refused").to_string();
    assert!(err.contains("reflection_planes × slice_size"), "{err}");
}

/// §5's flux at depth on an object between the sample planes (issue #18 §1): the plate of
/// [`plate`] `depth` deep, against the floor at the same depth with the same albedo and no
/// plate. Both are seen through the same waves by the same refracted rays; the floor's caustic
/// is the volumes cut at its own depth (the cross-section's flux exact at any depth), the
/// plate's the sliced object image's, its slab's two sample planes interpolated in depth. The
/// mean radiance of the plate over the floor's is then what the sliced images keep of the flux
/// at that depth. Both methods run the same sliced images (the corrected method does not yet
/// change them): measured 0.9922 on the plane at 0.25 m (black until the slabs' seams,
/// `slices::SEAM`; the plane's caustic read at the plate's texels against the floor's own
/// target) and 1.0049, 0.9828, 1.0191 a quarter, a half and three quarters of the way
/// to the next plane — the linear interpolation in depth of the two planes' E_h, where the
/// cross-section's 1/E is quadratic; asserted within ±0.005 of those levels.
#[test]
fn sliced_plate_against_the_floor_at_its_depth() {
    let ctx = common::ctx();
    let mean = |v: &[f32]| v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
    let mut measured = Vec::new();
    for method in Method::ALL {
        for (depth, level) in [(0.25f32, 0.9922), (0.2625, 1.0049), (0.275, 0.9828), (0.2875, 1.0191)] {
            let mut with_plate = plate(depth);
            with_plate.method = method;
            let mut floor = with_plate.clone();
            floor.objects.clear();
            // The file's floor has the plate's albedo, 0.5.
            let Bottom::Constant { depth: d, .. } = &mut floor.bottom else {
                panic!("the plate's scene has a flat floor");
            };
            *d = depth;
            let render = |s: &Scene| SurfaceCaustics::new(&ctx, s).unwrap().render(&ctx).unwrap().spectral;
            let ratio = mean(&render(&with_plate)) / mean(&render(&floor));
            eprintln!("{method}: plate / floor at {depth} m: {ratio:.4}");
            measured.push((method, depth, ratio, level));
        }
    }
    for (method, depth, ratio, level) in measured {
        assert!(
            (ratio - level).abs() < 0.005,
            "{method}: plate / floor at {depth} m: {ratio}, measured level {level}"
        );
    }
}
