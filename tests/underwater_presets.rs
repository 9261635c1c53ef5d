//! §4 under water, tier: the GPU against the CPU reference, on the figure-8 presets (at
//! 64×48): shafts, caustics, the error budget, the volume model against light tracing.
use waterlight::reference::underwater::{render_with, Settings};
use waterlight::scene::{Method, Override, Scene};
use waterlight::underwater::{Parts, Underwater};
use waterlight::water_light::BandOptics;

mod common;
use common::*;

/// Preset `name` rendered by `method` (`-D method=…`).
fn preset_by(name: &str, method: Method) -> Scene {
    let set = Override::parse(&format!("method={method}")).unwrap();
    Scene::load_with(name, &[set]).unwrap().scene
}

/// The text of preset `name`'s file with `method = "…"` set at its top.
fn preset_text_by(name: &str, method: Method) -> String {
    let text = std::fs::read_to_string(format!("{}/assets/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    assert!(!text.contains("\nmethod ="), "{name} sets its method");
    format!("method = \"{method}\"\n{text}")
}

/// fig8a at 64×48, GPU vs reference part by part: ambient + Snell's window (relative RMSE
/// < 1e-3); shafts (< 0.3, means within 25%;
/// [`preset_shafts_with_petzold_water_match_the_reference`] holds them to the 3%); and
/// the caustic irradiance, compared per pixel only after box-filtering an 8×-supersampled
/// GPU render (512×384) down to 64×48. The GPU point-samples E at each pixel centre, the
/// reference averages the flux over the pixel's footprint, and at 64×48 a pixel spans several
/// cells of the caustic network. Box-filtered: means within 10%, relative RMSE < 0.45, the
/// maximum under 1.5× the reference's, lit pixels within 3%; what is left sits on the
/// teapot's silhouette and grazing lid, where the reference's pixel is one surface's
/// irradiance and the filtered GPU pixel a mix of surfaces. The corrected method (β per
/// fragment, the cross-section at each object point's depth).
#[test]
fn fig8a_small_matches_the_reference() {
    let mut scene = preset_by("fig8a", Method::Corrected);
    scene.set_size(64, 48).unwrap();
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let set = Settings {
        rays_per_m2: 30_000.0,
        step: 0.05,
        seed: 3,
    };
    let ambient = Parts {
        ambient: true,
        caustics: false,
        shafts: false,
    };
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let test = "fig8a_small_matches_the_reference";
    let (g, _) = p.render_parts(&c, ambient).unwrap();
    let (r, _) = render_with(&scene, set, false, ambient).unwrap();
    assert_images!(
        format!("{test}/ambient"),
        spectra(&scene, &g.spectral, &r),
        rel_rmse(&g.spectral, &r) < 1e-3,
        "ambient {}",
        rel_rmse(&g.spectral, &r)
    );
    let (g, _) = p.render_parts(&c, SHAFTS).unwrap();
    let (r, _) = render_with(&scene, set, false, SHAFTS).unwrap();
    let shafts = || spectra(&scene, &g.spectral, &r);
    assert_images!(
        format!("{test}/shafts"),
        shafts(),
        rel_rmse(&g.spectral, &r) < 0.3,
        "shafts {}",
        rel_rmse(&g.spectral, &r)
    );
    assert_images!(
        format!("{test}/shafts"),
        shafts(),
        (m(&g.spectral) / m(&r) - 1.0).abs() < 0.25,
        "shaft means"
    );
    let (_, r) = render_with(&scene, set, false, CAUSTICS).unwrap();
    const SS: usize = 8;
    let mut fine = scene.clone();
    fine.set_size(64 * SS, 48 * SS).unwrap();
    let (_, g) = Underwater::new(&c, &fine).unwrap().render_parts(&c, CAUSTICS).unwrap();
    let nb = scene.bands.len();
    let mut box_filtered = vec![0.0f32; 64 * 48 * nb];
    for (i, v) in g.iter().enumerate() {
        let (px, b) = (i / nb, i % nb);
        let (x, y) = (px % (64 * SS) / SS, px / (64 * SS) / SS);
        box_filtered[(y * 64 + x) * nb + b] += v / (SS * SS) as f32;
    }
    let g = box_filtered;
    let caustics = || spectra(&scene, &g, &r);
    let test = format!("{test}/caustics");
    assert_images!(
        test,
        caustics(),
        (m(&g) / m(&r) - 1.0).abs() < 0.1,
        "caustic means {} vs {}",
        m(&g),
        m(&r)
    );
    let e = rel_rmse(&g, &r);
    assert_images!(test, caustics(), e < 0.45, "caustic per-pixel relative RMSE {e}");
    let max = |v: &[f32]| v.iter().copied().fold(0.0f32, f32::max);
    assert_images!(
        test,
        caustics(),
        max(&g) < 1.5 * max(&r),
        "caustic max {} vs {}",
        max(&g),
        max(&r)
    );
    let lit = |v: &[f32]| v.chunks(nb).filter(|p| p.iter().any(|&x| x > 0.0)).count() as f32;
    assert_images!(
        test,
        caustics(),
        (lit(&g) / lit(&r) - 1.0).abs() < 0.03,
        "lit pixels {} vs {}",
        lit(&g),
        lit(&r)
    );
}

/// fig8a at 64×48 with the same wavy surface, teapot and view, but custom isotropic water
/// (a = 0.05, b = 0.02): the vertex radiance is then smooth and the shafts match the reference
/// closely, pinning down E_⊥ (foci clamps included), shadows and the tetrahedra's chord
/// integrals apart from the Petzold peak's interpolation: relative RMSE < 0.012, means within
/// 0.5%. The corrected method.
#[test]
fn fig8a_isotropic_shafts_match_the_reference() {
    let text = preset_text_by("fig8a", Method::Corrected);
    let text = text.replace(
        "type = \"jerlov\"\njerlov = \"IB\"",
        "type = \"custom\"\na = 0.05\nb = 0.02\nphase = \"isotropic\"",
    );
    assert!(text.contains("phase = \"isotropic\""), "fig8a's water section changed");
    let mut scene = Scene::from_toml(&text, "fig8a, isotropic water").unwrap();
    scene.set_size(64, 48).unwrap();
    let c = ctx();
    let (g, _) = Underwater::new(&c, &scene).unwrap().render_parts(&c, SHAFTS).unwrap();
    let set = Settings {
        rays_per_m2: 30_000.0,
        step: 0.05,
        seed: 3,
    };
    let (r, _) = render_with(&scene, set, false, SHAFTS).unwrap();
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let test = "fig8a_isotropic_shafts_match_the_reference";
    let images = || spectra(&scene, &g.spectral, &r);
    let e = rel_rmse(&g.spectral, &r);
    assert_images!(test, images(), e < 0.012, "isotropic shafts relative RMSE {e}");
    let ratio = m(&g.spectral) / m(&r);
    assert_images!(
        test,
        images(),
        (ratio - 1.0).abs() < 0.005,
        "isotropic shaft means: GPU / reference {ratio}"
    );
}

/// The shafts of a scene, GPU and reference, and how they compare.
struct Shafts {
    /// Relative RMSE of the GPU's against the reference's.
    error: f32,
    /// GPU mean / reference mean.
    ratio: f32,
    scene: Scene,
    gpu: Vec<f32>,
    reference: Vec<f32>,
}

impl Shafts {
    fn images(&self) -> (waterlight::output::Image, waterlight::output::Image) {
        spectra(&self.scene, &self.gpu, &self.reference)
    }
}

/// Shafts of a preset at 64×48 with Petzold water, GPU (by `method`: β at the vertices in the
/// thesis's, per fragment in the corrected one) against the reference.
fn preset_shafts(name: &str, method: Method) -> Shafts {
    let mut scene = preset_by(name, method);
    scene.set_size(64, 48).unwrap();
    let c = ctx();
    let (g, _) = Underwater::new(&c, &scene).unwrap().render_parts(&c, SHAFTS).unwrap();
    let set = Settings {
        rays_per_m2: 30_000.0,
        step: 0.05,
        seed: 3,
    };
    let (r, _) = render_with(&scene, set, false, SHAFTS).unwrap();
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let (error, ratio) = (rel_rmse(&g.spectral, &r), m(&g.spectral) / m(&r));
    eprintln!(
        "{name} method = {method}: relative RMSE {error:.4}, means GPU / reference {ratio:.4} (reference mean {:e}, {} objects)",
        m(&r),
        scene.objects.len()
    );
    Shafts {
        error,
        ratio,
        scene,
        gpu: g.spectral,
        reference: r,
    }
}

/// The presets' shafts in their Petzold (Jerlov IB) water at 64×48 against the reference, by
/// both methods: the corrected one (β per fragment) within the 3% (relative RMSE and
/// means); the thesis's (β at the tetrahedron vertices, interpolated) makes the shafts clearly
/// too bright, the forward peak interpolated over the tetrahedra (the ratio of the means 0.05
/// or more above the corrected one), and is held at its measured level: means GPU / reference
/// 1.1923 on both (relative RMSE 0.217; the corrected method 1.0012 and 1.0013, 0.0082),
/// asserted under [`THESIS_SHAFTS`].
#[test]
fn preset_shafts_with_petzold_water_match_the_reference() {
    let test = "preset_shafts_with_petzold_water_match_the_reference";
    for (n, thesis_level) in ["fig8a", "fig8b"].into_iter().zip(THESIS_SHAFTS) {
        let fragment = preset_shafts(n, Method::Corrected);
        let (e, ratio) = (fragment.error, fragment.ratio);
        let test = format!("{test}/{n}_corrected");
        assert_images!(
            test,
            fragment.images(),
            e < 0.03,
            "{n}: corrected (β per fragment), shafts relative RMSE {e}"
        );
        assert_images!(
            test,
            fragment.images(),
            (ratio - 1.0).abs() < 0.03,
            "{n}: corrected (β per fragment), shaft means GPU / reference {ratio}"
        );
        let thesis = preset_shafts(n, Method::Thesis);
        let vertex = thesis.ratio;
        assert_images!(
            format!("{test}/{n}_thesis"),
            thesis.images(),
            vertex > ratio + 0.05 && vertex < thesis_level,
            "{n}: thesis (β at the vertices) means {vertex} vs corrected {ratio}, the thesis's level {thesis_level}"
        );
    }
}

/// The thesis method's shaft means GPU / reference on fig8a and fig8b at 64×48 (measured
/// 1.1923 on both; [`preset_shafts_with_petzold_water_match_the_reference`]).
const THESIS_SHAFTS: [f32; 2] = [1.21, 1.21];

/// fig8a's surface and water depth seen along the beams: the eye 1 m above the sand (no
/// objects), 21° up with a 76° field of view, the sun at zenith 45° ahead, isotropic custom water
/// (a = 0.05, b = 0.02), 32×24. The viewing rays run within a few tens of degrees of the
/// refracted beams, so each pixel integrates E_⊥ along one beam over metres, where a view
/// across the beams averages many volumes.
fn along_beam_scene(planes_scale: usize) -> Scene {
    let text = preset_text_by("fig8a", Method::Corrected);
    let mut text = text
        .replace(
            "type = \"jerlov\"\njerlov = \"IB\"",
            "type = \"custom\"\na = 0.05\nb = 0.02\nphase = \"isotropic\"",
        )
        .replace("position = [0.0, -3.0, -4.2]", "position = [0.0, -3.0, -5.0]")
        .replace("look_at = [0.0, 6.0, -2.0]", "look_at = [0.0, 6.0, -1.55]")
        .replace("fov_deg = 60.0", "fov_deg = 76.0")
        .replace("zenith_deg = 35.0", "zenith_deg = 45.0")
        .replace(
            "planes = 13\nspacing = 0.5",
            &format!(
                "planes = {}\nspacing = {}",
                13 * planes_scale,
                0.5 / planes_scale as f32
            ),
        );
    let objects = text.find("[[objects]]").expect("fig8a has an object");
    let end = text[objects..].find("[spectrum]").map(|i| objects + i).unwrap();
    text.replace_range(objects..end, "");
    for key in ["-1.55", "fov_deg = 76", "zenith_deg = 45", "phase = \"isotropic\""] {
        assert!(text.contains(key), "fig8a's text changed: {key}");
    }
    let mut scene = Scene::from_toml(&text, "fig8a seen along the beams").unwrap();
    assert!(scene.objects.is_empty());
    scene.set_size(32, 24).unwrap();
    scene
}

/// The along-beam view (see [`along_beam_scene`]): the reference's exact chords have converged
/// (steps 0.05 and 0.0125 m within 1e-3 relative RMSE), and the GPU's error is its
/// sample-plane spacing: it falls to under half with 4× the planes, and stays under 0.04 (mean
/// within 1%) with the preset's 13 × 0.5 m, under 0.02 (0.5%) with 4×. Each slab carries its
/// volume's flux through the shafts' per-slab factor (`underwater::shafts::
/// flux_conserving_factor`): interpolated linearly between the planes alone, E_⊥ ∝ 1/A(d) would
/// give each slab more (A(d) · lerp(1/A) ≥ 1 by the AM–HM inequality, focusing and defocusing
/// alike).
#[test]
fn along_beam_shafts_converge_to_the_exact_chord_reference() {
    let scene = along_beam_scene(1);
    let set = |step| Settings {
        rays_per_m2: 1.0,
        step,
        seed: 1,
    };
    let (r, _) = render_with(&scene, set(0.05), false, SHAFTS).unwrap();
    let (r_fine, _) = render_with(&scene, set(0.0125), false, SHAFTS).unwrap();
    let test = "along_beam_shafts_converge_to_the_exact_chord_reference";
    let conv = rel_rmse(&r, &r_fine);
    assert_images!(
        format!("{test}/reference_steps"),
        spectra(&scene, &r, &r_fine),
        conv < 1e-3,
        "reference: steps 0.05 vs 0.0125 m differ by {conv}"
    );
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let c = ctx();
    let mut errors = Vec::new();
    let mut gpu = Vec::new();
    for scale in [1, 4] {
        let (g, _) = Underwater::new(&c, &along_beam_scene(scale))
            .unwrap()
            .render_parts(&c, SHAFTS)
            .unwrap();
        let (e, ratio) = (rel_rmse(&g.spectral, &r), m(&g.spectral) / m(&r));
        eprintln!("along the beams, planes ×{scale}: relative RMSE {e:.4}, means GPU / reference {ratio:.4}");
        errors.push((e, ratio));
        gpu.push(g.spectral);
    }
    let ((e1, m1), (e4, m4)) = (errors[0], errors[1]);
    assert_images!(
        format!("{test}/preset_planes"),
        spectra(&scene, &gpu[0], &r),
        e1 < 0.04 && (m1 - 1.0).abs() < 0.01,
        "preset planes: RMSE {e1}, mean ratio {m1}"
    );
    assert_images!(
        format!("{test}/4x_planes"),
        spectra(&scene, &gpu[1], &r),
        e4 < 0.02 && (m4 - 1.0).abs() < 0.005,
        "4× planes: RMSE {e4}, mean ratio {m4}"
    );
    assert_images!(
        format!("{test}/4x_planes"),
        spectra(&scene, &gpu[1], &r),
        e4 < 0.5 * e1,
        "the error should be the plane spacing's: {e1} → {e4}"
    );
}

/// A preset at 64×48 with `planes_scale` × its sample planes (the same depth range), by
/// `method`.
fn preset_scene(name: &str, planes_scale: usize, method: Method) -> Scene {
    let mut scene = preset_by(name, method);
    scene.set_size(64, 48).unwrap();
    scene.underwater.planes *= planes_scale;
    scene.underwater.spacing /= planes_scale as f32;
    scene
}

/// The stencil caustics (figure 7) against the volume model they discretise, point for point:
/// `reference::underwater::volume_caustics` evaluates Σ E_⊥(P) max(0, −r·n) V(P) exactly at each
/// pixel's primary hit P (E_⊥ at P's own depth, shadow rays), so neither the pixel footprint
/// (the light-traced reference averages over it), nor its noise, nor the volume model's own
/// error (against light tracing: [`volume_model_floor_caustics_match_light_tracing`]) enters.
/// The front-face shader evaluates the same model at P (`water_light::caustics`, "Shading at
/// P"), so most pixels agree to float rounding; what is left is the shadow map against the
/// shadow rays (at the objects' contact shadows; a floor between the planes:
/// `underwater_closed_forms::floor_between_planes_gets_the_transmitted_flux`). Asserted on
/// fig8a and fig8b at 64×48 with the preset planes (the floor on plane 12): relative RMSE <
/// 0.03, means within 2% (measured 0.0199 and 0.0157, 0.9948 and 1.0022).
#[test]
fn preset_caustics_match_the_volume_model() {
    let c = ctx();
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    for name in ["fig8a", "fig8b"] {
        let scene = preset_scene(name, 1, Method::Corrected);
        let want = waterlight::reference::underwater::volume_caustics(&scene).unwrap();
        let (_, e) = Underwater::new(&c, &scene).unwrap().render_parts(&c, CAUSTICS).unwrap();
        let (err, ratio) = (rel_rmse(&e, &want), m(&e) / m(&want));
        eprintln!("{name}: caustic irradiance vs the volume model: relative RMSE {err:.4}, means {ratio:.4}");
        let test = format!("preset_caustics_match_the_volume_model/{name}");
        let images = || spectra(&scene, &e, &want);
        assert_images!(test, images(), err < 0.03, "{name}: relative RMSE {err}");
        assert_images!(
            test,
            images(),
            (ratio - 1.0).abs() < 0.02,
            "{name}: means GPU / volume model {ratio}"
        );
    }
}

/// Whole image and parts of a preset at 64×48 against the reference, with the caustics
/// compared through the same filter: the GPU's caustic radiance rendered with
/// `CAUSTIC_SUPERSAMPLING`² samples a pixel and box-filtered to the reference's pixels (whose
/// light tracing averages each hit's radiance over its pixel).
fn preset_error_budget(name: &str, method: Method) -> Budget {
    let scene = preset_scene(name, 1, method);
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let ambient = Parts {
        ambient: true,
        caustics: false,
        shafts: false,
    };
    let set = |seed| Settings {
        rays_per_m2: 20_000.0,
        step: 0.05,
        seed,
    };
    let (all, _) = p.render_parts(&c, Parts::ALL).unwrap();
    let (ga, _) = p.render_parts(&c, ambient).unwrap();
    let (gs, _) = p.render_parts(&c, SHAFTS).unwrap();
    let (ra, _) = render_with(&scene, set(1), false, ambient).unwrap();
    let (rs, _) = render_with(&scene, set(1), false, SHAFTS).unwrap();
    let (rc, _) = render_with(&scene, set(1), false, CAUSTICS).unwrap();
    let (rc2, _) = render_with(&scene, set(2), false, CAUSTICS).unwrap();
    const SS: usize = waterlight::underwater::CAUSTIC_SUPERSAMPLING;
    let mut fine = scene.clone();
    fine.set_size(64 * SS, 48 * SS).unwrap();
    let (g, _) = Underwater::new(&c, &fine).unwrap().render_parts(&c, CAUSTICS).unwrap();
    let nb = scene.bands.len();
    let mut gc = vec![0.0f32; 64 * 48 * nb];
    for (i, v) in g.spectral.iter().enumerate() {
        let (px, b) = (i / nb, i % nb);
        let (x, y) = (px % (64 * SS) / SS, px / (64 * SS) / SS);
        gc[(y * 64 + x) * nb + b] += v / (SS * SS) as f32;
    }
    let sum = |a: &[f32], b: &[f32], c: &[f32]| -> Vec<f32> { (0..a.len()).map(|i| a[i] + b[i] + c[i]).collect() };
    let reference = sum(&ra, &rs, &rc);
    let matched = sum(&ga.spectral, &gs.spectral, &gc);
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let out = Budget {
        point: rel_rmse(&all.spectral, &reference),
        matched: rel_rmse(&matched, &reference),
        caustic: rel_rmse(&gc, &rc),
        means: m(&gc) / m(&rc),
        noise: rel_rmse(&rc, &rc2) / 2f32.sqrt(),
        images: BudgetImages {
            point: spectra(&scene, &all.spectral, &reference),
            matched: spectra(&scene, &matched, &reference),
            caustic: spectra(&scene, &gc, &rc),
            noise: spectra(&scene, &rc, &rc2),
        },
    };
    eprintln!(
        "{name} ({method}) 64×48 against the reference: whole image {:.4} point-sampled, {:.4} with the caustics matched; \
         ambient {:.2e}, shafts {:.4}; caustic radiance (matched) {:.4}, means {:.4}, reference noise {:.4}",
        out.point,
        out.matched,
        rel_rmse(&ga.spectral, &ra),
        rel_rmse(&gs.spectral, &rs),
        out.caustic,
        out.means,
        out.noise
    );
    out
}

/// A preset's error budget against the reference ([`preset_error_budget`]): relative RMSE
/// against the reference's whole image, except the caustics' (against its own caustics).
struct Budget {
    /// The whole image, point-sampled.
    point: f32,
    /// The whole image, the caustics matched.
    matched: f32,
    /// The caustic radiance, matched.
    caustic: f32,
    /// The caustic means, matched: GPU / reference.
    means: f32,
    /// The reference's caustic noise (two seeds).
    noise: f32,
    /// The (actual, expected) images of each figure.
    images: BudgetImages,
}

type Pair = (waterlight::output::Image, waterlight::output::Image);

/// The images behind [`Budget`]'s figures, for its failure images.
struct BudgetImages {
    point: Pair,
    matched: Pair,
    caustic: Pair,
    noise: Pair,
}

/// The volume model itself against light tracing, both box-filtered over the same cells of the
/// floor's plane (fig8a's sample plane 12 at 6 m, where the floor lies; no objects: the plane
/// maps ignore them): `plane_irradiance_at`'s E_h averaged over 16 × 16 texels (one surface
/// cell, 0.3125 m) against `light_trace::caustics_on_plane` on the same cells (400 rays a cell).
/// The texels point-sample the cross-sections, and near a focus a cross-section is a sliver
/// finer than a texel, so the error falls as more texels are averaged a cell; at 16 × 16 what
/// is left is the model: each surface triangle's light spread uniformly over its cross-section
/// (flux / area) rather than each ray refracted by the interpolated normal. Asserted: relative
/// RMSE < 0.12 at 16 × 16 and below the 8 × 8 figure, means within 2%, light tracing's noise
/// (two seeds) under 2%.
#[test]
fn volume_model_floor_caustics_match_light_tracing() {
    let scene = preset_scene("fig8a", 1, Method::Corrected);
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let per_cell = |agg: usize| {
        let (maps, (lo, hi), [mw, mh]) = p.plane_irradiance_at(&c, agg).unwrap();
        floor_cells_against_light_tracing(&scene, &maps, (lo, hi), [mw, mh], agg)
    };
    let (coarse, _, _, _) = per_cell(8);
    let (err, ratio, noise, images) = per_cell(16);
    eprintln!(
        "fig8a floor plane, per surface cell: relative RMSE {err:.4} from 16 × 16 texels ({coarse:.4} from 8 × 8), \
         means {ratio:.4}, light-tracing noise {noise:.4}"
    );
    let test = "volume_model_floor_caustics_match_light_tracing";
    assert!(noise < 0.02, "light tracing's noise {noise}");
    assert_images!(
        test,
        images,
        (ratio - 1.0).abs() < 0.02,
        "means volume model / light tracing {ratio}"
    );
    assert_images!(
        test,
        images,
        err < 0.12 && err < coarse,
        "per-cell relative RMSE {err} (8 × 8: {coarse})"
    );
}

/// Plane 12's map averaged over `agg` × `agg` texels a surface cell against light tracing on
/// the same cells: (relative RMSE, means map / light tracing, light tracing's noise, the two
/// per-cell maps as images for a failure).
fn floor_cells_against_light_tracing(
    scene: &Scene,
    maps: &[Vec<f32>],
    (lo, hi): (glam::Vec2, glam::Vec2),
    [mw, mh]: [usize; 2],
    agg: usize,
) -> (f32, f32, f32, Pair) {
    let k = 11;
    assert!(
        (scene.underwater.spacing * (k + 1) as f32 - 6.0).abs() < 1e-6,
        "plane 12 at the floor's depth"
    );
    let light = waterlight::scene::lighting::Lighting::new(scene);
    let bands = BandOptics::all(scene, &light);
    let nb = bands.len();
    let (mesh, _) = waterlight::underwater::volumes(scene, &bands, &light).unwrap();
    let (cw, ch) = (mw / agg, mh / agg);
    let texel = (hi - lo) / glam::Vec2::new(mw as f32, mh as f32);
    // The cells' rows from the top (hi.y) down, as the maps' rows.
    let (cmin, cmax) = (
        glam::Vec2::new(lo.x, hi.y - (ch * agg) as f32 * texel.y),
        glam::Vec2::new(lo.x + (cw * agg) as f32 * texel.x, hi.y),
    );
    let trace = |seed| {
        waterlight::reference::light_trace::caustics_on_plane(
            &mesh,
            light.sun_dir,
            &bands.iter().map(|b| b.e_sun).collect::<Vec<_>>(),
            waterlight::water_light::path_index(&bands),
            &bands.iter().map(|b| b.n).collect::<Vec<_>>(),
            &bands.iter().map(|b| b.c).collect::<Vec<_>>(),
            6.0,
            cmin,
            cmax,
            cw,
            ch,
            400,
            seed,
        )
    };
    let (lt, lt2) = (trace(5), trace(6));
    let (mut g, mut r, mut r2) = (Vec::new(), Vec::new(), Vec::new());
    for b in 0..nb {
        for j in 0..ch {
            for i in 0..cw {
                let mut sum = 0.0;
                for jj in 0..agg {
                    for ii in 0..agg {
                        let row = ch * agg - 1 - (j * agg + jj); // light tracing's row j from the bottom
                        sum += maps[k][(row * mw + i * agg + ii) * nb + b];
                    }
                }
                g.push(sum / (agg * agg) as f32);
                r.push(lt[b][j * cw + i]);
                r2.push(lt2[b][j * cw + i]);
            }
        }
    }
    let m = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    // The cells band after band, row j from the bottom, as an image (row 0 at the top).
    let image = |v: &[f32]| {
        let mut px = vec![0.0f32; cw * ch * nb];
        for (k, &e) in v.iter().enumerate() {
            let (b, j, i) = (k / (cw * ch), k / cw % ch, k % cw);
            px[((ch - 1 - j) * cw + i) * nb + b] = e;
        }
        waterlight::kit::spectral_to_image(cw, ch, &scene.bands, &px)
    };
    let images = (image(&g), image(&r));
    (rel_rmse(&g, &r), m(&g) / m(&r), rel_rmse(&r, &r2) / 2f32.sqrt(), images)
}

/// fig8a's error budget at 64×48 (see [`preset_error_budget`]) by the corrected method; limits
/// at [`LIMIT_8A`]. With the pixel footprints matched the whole image is within the 3%
/// (asserted under 1%); point-sampled it is not, because the caustic lines are far finer than
/// these pixels (an 80×60 or 64×48 image aliases them; the reference averages them).
#[test]
fn fig8a_error_budget() {
    assert_error_budget("fig8a_error_budget", "fig8a", Method::Corrected, LIMIT_8A);
}

/// fig8b's error budget at 64×48 (see [`preset_error_budget`]) by the corrected method.
#[test]
fn fig8b_error_budget() {
    assert_error_budget("fig8b_error_budget", "fig8b", Method::Corrected, LIMIT_8B);
}

/// fig8a's and fig8b's error budgets by the thesis method, held at its measured levels
/// ([`THESIS_LIMIT_8A`], [`THESIS_LIMIT_8B`]): β at the tetrahedron vertices (the shafts'
/// forward peak interpolated, too bright) and the corner intensities interpolated through the
/// sub-volumes (the caustics between the planes; the floor lies on a plane in both presets).
#[test]
fn thesis_error_budgets() {
    assert_error_budget("thesis_error_budgets/fig8a", "fig8a", Method::Thesis, THESIS_LIMIT_8A);
    assert_error_budget("thesis_error_budgets/fig8b", "fig8b", Method::Thesis, THESIS_LIMIT_8B);
}

/// The preset's [`preset_error_budget`] by `method` within `limits` (whole image matched,
/// point-sampled, caustic radiance matched, |caustic means − 1|), the reference's caustic noise
/// under 1%.
fn assert_error_budget(test: &str, name: &str, method: Method, limits: (f32, f32, f32, f32)) {
    let Budget {
        point,
        matched,
        caustic,
        means,
        noise,
        images,
    } = preset_error_budget(name, method);
    assert_images!(
        format!("{test}/reference_noise"),
        images.noise,
        noise < 0.01,
        "reference caustic noise {noise}"
    );
    let whole = if matched < limits.0 {
        images.point
    } else {
        images.matched
    };
    assert_images!(
        format!("{test}/whole_image"),
        whole,
        matched < limits.0 && point < limits.1,
        "whole image: matched {matched}, point {point}"
    );
    assert_images!(
        format!("{test}/caustics"),
        images.caustic,
        caustic < limits.2 && (means - 1.0).abs() < limits.3,
        "caustics: {caustic}, means {means}"
    );
}

/// fig8a's limits: (whole image matched, point-sampled, caustic radiance matched, |caustic
/// means − 1|). The caustics are compared through the same pixel filter on both sides (the
/// reference averages each hit's radiance over its pixel, the GPU box-filters its
/// `CAUSTIC_SUPERSAMPLING`² samples a pixel), so what the matched figures leave is the volume
/// model's and the sampling's error.
const LIMIT_8A: (f32, f32, f32, f32) = (0.01, 0.20, 0.07, 0.03);

/// fig8b's limits, as [`LIMIT_8A`].
const LIMIT_8B: (f32, f32, f32, f32) = (0.01, 0.19, 0.05, 0.02);

/// The thesis method's levels on fig8a, as [`LIMIT_8A`] (measured: whole image matched 0.0971,
/// point-sampled 0.2094, caustics 0.0451, means 0.9915; the corrected method 0.0053, 0.1852,
/// 0.0479, 0.9905). The whole image is the shafts' +19% (the caustics, the teapot's between
/// the planes, lose nothing by the interpolation at this size).
const THESIS_LIMIT_8A: (f32, f32, f32, f32) = (0.105, 0.22, 0.05, 0.015);

/// The thesis method's levels on fig8b, as [`LIMIT_8A`] (measured: whole image matched 0.0973,
/// point-sampled 0.2095, caustics 0.0315, means 1.0030; the corrected method 0.0045, 0.1852,
/// 0.0315, 1.0029).
const THESIS_LIMIT_8B: (f32, f32, f32, f32) = (0.105, 0.22, 0.035, 0.01);

/// The shafts' "under the floor" cull (`water_light::cull`): fig8a's last slab (6.0–6.5 m) lies
/// under its flat floor at 6 m and is left out; the same floor given as a slope of 0° (which
/// the cull does not know as flat) keeps it, and the flat one draws fewer sub-volumes. The two
/// images agree to rounding: relative RMSE under 1e-5.
#[test]
fn shafts_under_the_floor_are_left_out_exactly() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/fig8a.toml")).unwrap();
    let slope = text.replace(
        "kind = \"constant\"\ndepth = 6.0",
        "kind = \"slope\"\ndepth = 6.0\nslope_deg = 0.0\nmin_depth = 0.5\nmax_depth = 30.0",
    );
    assert_ne!(slope, text, "fig8a's floor changed");
    let load = |t: &str| {
        let mut s = Scene::from_toml(t, "fig8a variant").unwrap();
        s.set_size(64, 48).unwrap();
        s
    };
    let c = ctx();
    let (flat, sloped) = (load(&text), load(&slope));
    let (a, _) = Underwater::new(&c, &flat).unwrap().render_parts(&c, SHAFTS).unwrap();
    let (b, _) = Underwater::new(&c, &sloped).unwrap().render_parts(&c, SHAFTS).unwrap();
    let e = rel_rmse(&a.spectral, &b.spectral);
    eprintln!("shafts with the under-floor cull vs without: relative RMSE {e:.2e}");
    assert_images!(
        "shafts_under_the_floor_are_left_out_exactly",
        spectra(&flat, &a.spectral, &b.spectral),
        e < 1e-5,
        "relative RMSE {e}"
    );
    assert!(a.spectral.iter().any(|&v| v > 0.0), "shafts drawn");
}
