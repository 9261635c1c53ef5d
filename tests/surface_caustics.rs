//! §5 seen from above: closed forms under a flat surface, the sliced object images against
//! exact ray tracing, the animation's determinism, and the GPU against the CPU reference.
use waterlight::gl::{BackendChoice, Context};
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::scene::Scene;
use waterlight::surface_caustics::model::Band;
use waterlight::surface_caustics::SurfaceCaustics;

fn ctx() -> Context {
    Context::new(BackendChoice::Egl).expect("headless GL (EGL)")
}

/// A flat surface over a flat floor `depth` deep, an orthographic camera looking straight
/// down from 1 m, the sun at `zenith`, no sky; `extra` adds tables (objects …).
fn flat(depth: f32, zenith: f32, extra: &str) -> Scene {
    let text = format!(
        r#"
name = "flat"
pipeline = "surface_caustics"
[image]
width = 40
height = 30
[camera]
projection = "orthographic"
position = [0.0, 0.0, 1.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
height = 1.5
[sun]
zenith_deg = {zenith}
azimuth_deg = 0.0
irradiance = 1.8
[sky]
model = "none"
[water]
type = "jerlov"
jerlov = "II"
index = 1.34
[surface]
kind = "flat"
min = [-2.0, -2.0]
max = [2.0, 2.0]
cells = [16, 16]
[bottom]
kind = "constant"
depth = {depth}
albedo = 0.5
[surface_caustics]
planes = 4
spacing = 0.1
slice_size = 64
floor_size = 256
reflection_planes = 4
shadow_map = 256
[spectrum]
bands = 4
{extra}
"#
    );
    Scene::from_toml(&text, "flat.toml").expect("scene")
}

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

#[test]
fn flat_floor_matches_the_closed_form() {
    flat_floor_matches_with_planes(None);
}

/// The floor's light does not depend on where the sample planes lie: planes reaching below the
/// floor (7 × 0.09 m over a 0.5 m floor: cut between two planes), and planes whose depth only
/// rounds to the floor's (6 × 0.083333 m), which once left the view without a floor (deep water).
#[test]
fn flat_floor_matches_the_closed_form_whatever_the_planes() {
    flat_floor_matches_with_planes(Some((7, 0.09)));
    flat_floor_matches_with_planes(Some((6, 0.083333)));
}

fn flat_floor_matches_with_planes(planes: Option<(usize, f32)>) {
    let ctx = ctx();
    let mut scene = flat(0.5, 30.0, "");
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

/// A small wavy scene: the teapot on the floor 0.4 m deep (submerged) or, with `z` = −0.15,
/// standing half out of the water; camera above looking down at 45°.
fn wavy(teapot_z: f32, planes: usize, spacing: f32) -> Scene {
    wavy_view(teapot_z, planes, spacing, 40.0, -0.3)
}

/// [`wavy`] seen with a vertical field of view of `fov` degrees, looking at (0, 0, `look_z`).
fn wavy_view(teapot_z: f32, planes: usize, spacing: f32, fov: f32, look_z: f32) -> Scene {
    let text = format!(
        r#"
name = "wavy"
pipeline = "surface_caustics"
[image]
width = 64
height = 48
[camera]
position = [0.0, -1.1, 1.0]
look_at = [0.0, 0.0, {look_z}]
fov_deg = {fov}
[sun]
zenith_deg = 30.0
azimuth_deg = 110.0
irradiance = 1.8
[sky]
model = "preetham"
turbidity = 2.5
[water]
type = "jerlov"
jerlov = "IB"
[surface]
kind = "waves"
min = [-1.5, -1.5]
max = [1.5, 1.5]
cells = [96, 96]
[[surface.waves]]
amplitude = 0.006
wavelength = 0.45
direction_deg = 60.0
[[surface.waves]]
amplitude = 0.004
wavelength = 0.3
direction_deg = 150.0
[bottom]
kind = "constant"
depth = 0.4
albedo = 0.5
[surface_caustics]
planes = {planes}
spacing = {spacing}
slice_size = 256
floor_size = 1024
reflection_planes = 12
reflected_planes = 4
reflected_spacing = 0.1
shadow_map = 512
[[objects]]
model = "teapot"
position = [0.0, 0.0, {teapot_z}]
scale = 0.06
rotation_deg = [0.0, 0.0, -30.0]
albedo = 0.7
[spectrum]
bands = 4
"#
    );
    Scene::from_toml(&text, "wavy.toml").expect("scene")
}

/// Per-pixel relative RMSE of a against b over pixels with b > 0 (luminance-like: band sum).
fn rel_rmse(a: &[f32], b: &[f32], nb: usize) -> (f32, f32) {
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

fn vs_reference(scene: &Scene) -> (f32, f32) {
    let ctx = ctx();
    let gpu = SurfaceCaustics::new(&ctx, scene)
        .expect("pipeline")
        .render(&ctx)
        .expect("render");
    let set = waterlight::reference::surface_caustics::Settings {
        rays_per_m2: 1e6,
        radius: None,
        seed: 1,
    };
    let r = waterlight::reference::surface_caustics::render_with(scene, set, false).expect("reference");
    let nb = scene.bands.len();
    let lit = r.spectral.chunks(nb).filter(|p| p.iter().sum::<f32>() > 0.0).count();
    assert!(
        lit == r.spectral.len() / nb,
        "the reference sees water or objects everywhere"
    );
    rel_rmse(&gpu.spectral, &r.spectral, nb)
}

/// The submerged teapot through the waves against ray + light tracing, measured: the mean
/// agrees to 0.11%, per pixel the radiance differs by 4.2% (14.3% with the slabs' images
/// projected straight down, where the refraction mapping took the wrong point on steep faces
/// and at the sample planes; see `caustic_irradiance_matched_comparison`).
#[test]
fn submerged_teapot_matches_the_reference() {
    let (rmse, bias) = vs_reference(&wavy(-0.4, 8, 0.05));
    eprintln!("submerged teapot: per-pixel relative RMSE {rmse}, mean bias {bias}");
    assert!(bias.abs() < 0.01, "mean differs by {bias}");
    assert!(rmse < 0.07, "per-pixel relative RMSE {rmse}");
}

/// The teapot half out of the water: direct view, reflection, shadow on the water. Measured:
/// per-pixel relative RMSE 6.4%, mean bias −0.09% (13.0% with the images projected straight
/// down).
#[test]
fn emerging_teapot_matches_the_reference() {
    let (rmse, bias) = vs_reference(&wavy(-0.15, 8, 0.05));
    eprintln!("emerging teapot: per-pixel relative RMSE {rmse}, mean bias {bias}");
    assert!(bias.abs() < 0.01, "mean differs by {bias}");
    assert!(rmse < 0.09, "per-pixel relative RMSE {rmse}");
}

/// Frame k of the drop is the same whichever frames were computed before (what `--shard`
/// relies on), the ripples spread, and the teapot falls into the water.
#[test]
fn animation_frames_are_deterministic() {
    use waterlight::surface_caustics::animate::Animation;
    let mut scene = Scene::load("fig12a").expect("preset");
    scene.set_size(64, 48).expect("size");
    let mut a = Animation::new(&scene).expect("animation");
    let direct = a.scene_at(40).expect("frame");
    let mut b = Animation::new(&scene).expect("animation");
    for k in [0, 5, 60, 13] {
        b.scene_at(k).expect("frame");
    }
    let again = b.scene_at(40).expect("frame");
    let h = |s: &Scene| match &s.surface.field {
        waterlight::surface::HeightField::Ripples(f) => f.heights.clone(),
        _ => panic!("ripples expected"),
    };
    assert_eq!(h(&direct), h(&again), "bit-identical heights");
    assert_eq!(direct.objects[0].position, again.objects[0].position);
    assert!(h(&direct).iter().any(|&x| x.abs() > 1e-4), "ripples after the drop");
    let start = a.scene_at(0).expect("frame");
    assert!(start.objects[0].position.z > 0.0 && direct.objects[0].position.z < -0.3);
    let ctx = ctx();
    let mut p = SurfaceCaustics::new(&ctx, &direct).expect("pipeline");
    let one = p.render(&ctx).expect("render").spectral;
    p.set_scene(&ctx, &start).expect("frame 0");
    p.render(&ctx).expect("render");
    p.set_scene(&ctx, &again).expect("frame 40");
    assert_eq!(
        p.render(&ctx).expect("render").spectral,
        one,
        "same image after other frames"
    );
}

/// `set_scene` keeps the compiled programs and leaves nothing of the frame before: fig12a at
/// 64 × 48, rendered while the teapot falls (frame 10, above the water), then given a later
/// frame (40, under it) and then that frame with the sun moved, renders each byte for byte as
/// a pipeline built for it does, and links no program.
#[test]
fn set_scene_keeps_the_programs_and_renders_as_a_fresh_pipeline() {
    use waterlight::surface_caustics::animate::Animation;
    let mut scene = Scene::load("fig12a").expect("preset");
    scene.set_size(64, 48).expect("size");
    let mut a = Animation::new(&scene).expect("animation");
    let falling = a.scene_at(10).expect("frame");
    let later = a.scene_at(40).expect("frame");
    let mut sun_moved = later.clone();
    sun_moved.sun.zenith = 50f32.to_radians();
    let ctx = ctx();
    let bits = |s: &[f32]| s.iter().map(|v| v.to_bits()).collect::<Vec<u32>>();
    let mut p = SurfaceCaustics::new(&ctx, &falling).expect("pipeline");
    let mut before = bits(&p.render(&ctx).expect("render").spectral);
    for next in [&later, &sun_moved] {
        let linked = ctx.programs_linked();
        p.set_scene(&ctx, next).expect("set_scene");
        let moved = bits(&p.render(&ctx).expect("render").spectral);
        assert_eq!(ctx.programs_linked(), linked, "set_scene linked programs");
        let fresh = SurfaceCaustics::new(&ctx, next)
            .expect("pipeline")
            .render(&ctx)
            .expect("render");
        assert!(moved != before, "the frames differ");
        assert!(
            moved == bits(&fresh.spectral),
            "set_scene's frame differs from a fresh pipeline's"
        );
        before = moved;
    }
}

/// The close-up of the submerged teapot for the matched comparison of the caustic irradiance
/// ([`waterlight::reference::surface_caustics::matched_error`]'s method): [`wavy`]'s teapot
/// 0.4 m deep, seen with a 14° field of view at 48 × 36 pixels (each ~8 mm on the teapot), rendered
/// 4 × 4 times finer (192 × 144).
fn closeup(planes: usize, spacing: f32) -> Scene {
    let mut s = wavy_view(-0.4, planes, spacing, 14.0, -0.28);
    s.set_size(48 * SS, 36 * SS).expect("size");
    s
}

const SS: usize = 4;

/// The reference for the matched comparison: `MatchedSettings`'s (1.6·10⁷ rays per m² where
/// light reaches the teapot, r = 2.5 mm) with seed `seed`.
fn matched_reference(seed: u64) -> waterlight::reference::surface_caustics::Settings {
    waterlight::reference::surface_caustics::Settings {
        seed,
        ..waterlight::reference::surface_caustics::MatchedSettings::default().reference
    }
}

/// The GPU's caustic irradiance on the objects under the water, per pixel, from two renders
/// differing only in the objects' albedo (ρ, ρ/2), read with `view`'s exact paths.
fn gpu_irradiance(scene: &Scene, view: &waterlight::reference::surface_caustics::CausticView) -> Vec<f32> {
    let ctx = ctx();
    let render = |s: &Scene| {
        SurfaceCaustics::new(&ctx, s)
            .expect("pipeline")
            .render(&ctx)
            .expect("render")
            .spectral
    };
    let full = render(scene);
    let dim = waterlight::reference::surface_caustics::dimmed_below_water(scene, 0.5);
    view.gpu_irradiance(&full, &render(&dim), 0.5)
}

/// (GPU vs the exact reference, GPU vs the reference read where the sliced lookup reads it,
/// that sliced lookup vs exact): the caustic irradiance box-filtered over 4 × 4 sub-pixels. The
/// lookup is emulated as the GPU has it: images projected along the mean refracted view, the
/// cracks at the planes bridged from the lower half of the slab above (`Lookup::ObliqueBridged`).
fn matched_errors(
    scene: &Scene,
) -> (
    waterlight::reference::surface_caustics::Compared,
    waterlight::reference::surface_caustics::Compared,
    waterlight::reference::surface_caustics::Compared,
) {
    use waterlight::reference::surface_caustics as rsc;
    let view =
        rsc::caustic_view_with(scene, matched_reference(1), None, rsc::Lookup::ObliqueBridged).expect("reference");
    let e = gpu_irradiance(scene, &view);
    let keep = |i: usize| view.valid(i);
    (
        rsc::box_compare(&view, &e, &view.irradiance, SS, &keep),
        rsc::box_compare(&view, &e, &view.sliced, SS, &keep),
        rsc::box_compare(&view, &view.sliced, &view.irradiance, SS, &keep),
    )
}

/// The caustic irradiance on the submerged teapot (8 slabs × 5 cm, fig12a's earlier setting),
/// GPU against the reference under the matched comparison, normalised RMSE of the band sums
/// over the 262 output pixels that see only the teapot, 4 × 4 box (measured):
///
/// | comparison | now | one mid-plane a slab, r = 5 mm reference | straight down (before) |
/// |---|---|---|---|
/// | GPU vs exact | 7.6% (bias +0.5%) | 8.6% (bias +1.4%) | 38.3% (bias −5.1%) |
/// | the sliced lookup (CPU, exact geometry and light) vs exact | 5.6% | 5.2% | 36.8% |
/// | GPU vs the reference at the sliced lookup's points | 4.1% (bias +1.2%) | 6.9% (bias +2.4%) | 7.8% |
///
/// Now: the caustic of the slab's two sample planes interpolated in depth, against the
/// reference at r = 2.5 mm (`MatchedSettings`; at r = 5 mm its kernel read the teapot ~1.5%
/// low); with one mid-plane a slab against that reference: 7.3%, 4.5%. Straight down (measured
/// then: reference seed 1 vs 2 0.56%; no box 53.8%, 2 × 2 / 8 × 8 box 42.5% / 37.5%) the error
/// was the lookup's choice of the point: steep faces are thin rings in their slab's image and
/// rays slip through at the planes. Projected along the view the lookup is within 5.6% of exact
/// and the GPU follows it to 4.1% (the rest: the caustic taken from the planes, the volumes'
/// linear interpolation, texels, the shadow map).
#[test]
fn caustic_irradiance_matched_comparison() {
    let (exact, sliced, lookup) = matched_errors(&closeup(8, 0.05));
    eprintln!(
        "matched: GPU vs exact {:.4} (bias {:.4}, {} px), GPU vs sliced lookup {:.4} (bias {:.4}), lookup vs exact {:.4}",
        exact.nrmse, exact.bias, exact.pixels, sliced.nrmse, sliced.bias, lookup.nrmse
    );
    assert!(exact.pixels > 200, "{} pixels see only the teapot", exact.pixels);
    assert!(
        sliced.nrmse < 0.06,
        "GPU vs its lookup emulated on the CPU: {}",
        sliced.nrmse
    );
    assert!(sliced.bias.abs() < 0.03, "GPU vs its lookup: bias {}", sliced.bias);
    assert!(exact.nrmse < 0.09, "GPU vs exact: {}", exact.nrmse);
    assert!(exact.bias.abs() < 0.03, "GPU vs exact: bias {}", exact.bias);
    assert!(lookup.nrmse < 0.08, "the lookup vs exact: {}", lookup.nrmse);
}

/// The matched error against the number of slabs (teapot 0.4 m deep, the same 0.4 m cut into
/// 2 × 20 cm, 8 × 5 cm and 32 × 1.25 cm), measured: 11.1%, 7.6%, 3.8%, falling steadily with
/// the images projected along the refracted view (one mid-plane a slab: 13.2%, 7.3%, 4.0%;
/// against the r = 5 mm reference 14.5%, 8.6%, 5.8%; straight down it was 35.7%, 38.3%, 17.7%:
/// the lookup's cracks at the sample planes took a share of the pixels that did not shrink with
/// the spacing). The GPU follows its CPU-emulated lookup to 5.2%, 4.1%, 3.5% (measured).
#[test]
fn caustic_error_falls_with_more_planes() {
    let mut e = Vec::new();
    for (planes, spacing) in [(2, 0.2), (8, 0.05), (32, 0.0125)] {
        let (exact, sliced, _) = matched_errors(&closeup(planes, spacing));
        eprintln!(
            "{planes} slabs: GPU vs exact {:.4}, GPU vs its lookup {:.4}",
            exact.nrmse, sliced.nrmse
        );
        assert!(
            sliced.nrmse < 0.07,
            "{planes} slabs: GPU vs its lookup {}",
            sliced.nrmse
        );
        e.push(exact.nrmse);
    }
    assert!(e[1] < 0.8 * e[0], "8 slabs {} vs 2 slabs {}", e[1], e[0]);
    assert!(e[2] < 0.8 * e[1], "32 slabs {} vs 8 slabs {}", e[2], e[1]);
    assert!(e[2] < 0.05, "32 slabs: {}", e[2]);
}

/// The sliced approximation alone (the CPU's exact geometry and light, only the refraction
/// mapping's choice of the point), the close-up at 2, 8, 32 and 128 slabs over the same 0.4 m,
/// measured:
///
/// | lookup (measured against the r = 5 mm reference) | 2 | 8 | 32 | 128 slabs |
/// |---|---|---|---|---|
/// | images projected straight down (the thesis's) | 35.3% | 36.8% | 16.3% | 13.9% |
/// | the same, cracks at the planes bridged | 35.3% | 25.0% | 14.3% | 7.6% |
/// | images projected along the mean refracted view (the GPU's) | 11.5% | 5.8% | 3.2% | 2.8% |
///
/// Projected straight down, a steep face turned to the eye is a thin ring in its slab's image:
/// a ray crossing the mid-plane beside it, or crossing a face just under a sample plane (the
/// face lies in the slab above at the next crossing, in the slab below at this one: a crack),
/// falls through the object to the shadowed floor or the inside of its bottom, on a share of the
/// pixels that does not shrink with the spacing, so the error stalls. Projected along the view,
/// a ray along the projection meets in its slab's image exactly the point it meets, and the error
/// falls with the spacing, to ≈ 3% (what rays spread about the mean direction leave). Against
/// the r = 2.5 mm reference: along the view 12.4%, 6.2%, 3.3% at 2, 8, 32 slabs; straight down
/// 36.7% at 8, 14.0% at 128; bridged 7.8% at 128.
#[test]
fn sliced_lookup_converges_when_projected_along_the_view() {
    use waterlight::reference::surface_caustics as rsc;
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

/// fig12a at 160 × 120 (each pixel rendered 8 × 8, 1280 × 960) at time `t` with `planes` slabs
/// over the same 0.4 m: the matched comparison of `reference::surface_caustics::matched_error`
/// (what the benchmark prints).
fn fig12a_matched(t: f32, planes: usize) -> waterlight::reference::surface_caustics::Matched {
    use waterlight::reference::surface_caustics as rsc;
    let mut scene = Scene::load("fig12a").expect("preset");
    scene.set_size(160, 120).expect("size");
    scene.surface.time = t;
    let depth = scene.surface_caustics.planes as f32 * scene.surface_caustics.spacing;
    scene.surface_caustics.planes = planes;
    scene.surface_caustics.spacing = depth / planes as f32;
    waterlight::surface_caustics::animate::at_time(&mut scene).expect("frame");
    let ctx = ctx();
    let m = rsc::matched_error(&scene, rsc::MatchedSettings::default(), &mut |s| {
        Ok(SurfaceCaustics::new(&ctx, s)?.render(&ctx)?.spectral)
    })
    .expect("matched error");
    eprintln!(
        "fig12a at {t} s, {planes} slabs: caustic {:.4} (bias {:.4}, {} px), image {:.4}, without glints {:.4} ({} glint px); by kind {:?}",
        m.caustic.nrmse, m.caustic.bias, m.caustic.pixels, m.image_nrmse, m.image_nrmse_no_glints, m.glint_pixels, m.image_by_kind
    );
    m
}

/// fig12a's still (1.5 s, half a second after the drop, the ripples at their strongest) with
/// the preset's 16 slabs × 2.5 cm, measured: caustic irradiance on the teapot 12.3% (bias
/// −7.1%, 85 pixels), radiance 13.9% with the 230 glint pixels masked (floor 13.9%, the teapot
/// 7.0%); with 8 slabs × 5 cm (the preset's earlier setting) 18.2% (bias −5.8%), the teapot's
/// radiance 13.9%. The caustic error here is a few pixels on the lid's knob: focused light near
/// a sample plane lands on the knob's steep faces, which the slab's plane patterns light along
/// the whole face (one output pixel, (79, 57), at +7 × the mean at 32 slabs, 48%: where the foci
/// fall against the planes), the sliced approximation's weakness the thesis's method has
/// (`fig12a_calm_frame_is_within_three_percent` for the frames after). Before the caustic was
/// interpolated between the slab's two planes (one mid-plane a slab): 16.1% / 34.8% / 16.8% at
/// 8 / 16 / 32 slabs. These limits guard the present pipeline.
#[test]
fn fig12a_matched_error() {
    let m = fig12a_matched(1.5, 16);
    assert!(m.caustic.pixels > 60, "{} pixels", m.caustic.pixels);
    assert!(m.caustic.nrmse < 0.14, "caustic irradiance: {}", m.caustic.nrmse);
    assert!(m.caustic.bias.abs() < 0.09, "caustic bias: {}", m.caustic.bias);
    assert!(
        m.image_nrmse_no_glints < 0.16,
        "radiance without glints: {}",
        m.image_nrmse_no_glints
    );
    assert!(m.glint_pixels < 400, "{} glint pixels", m.glint_pixels);
}

/// fig12a two seconds on (3.5 s: the teapot at rest, the ripples spread and calmer), the
/// caustic irradiance on the teapot against the reference, measured (134 pixels): 2.8% (bias
/// +0.8%) with the preset's 16 slabs × 2.5 cm, 3.3% (+0.5%) with 8 × 5 cm, 2.5% with 32; at
/// 2.5 s 4.2%, 6.3%, 3.8%; at 3.0 s 3.1% (16) and 3.6% (8). The reference itself: seed against
/// seed 0.16%, r = 2.5 mm against 1.25 mm 1.2% (the GPU at 16 slabs against the 1.25 mm one:
/// 2.8%).
#[test]
fn fig12a_calm_frame_is_within_three_percent() {
    let preset = fig12a_matched(3.5, 16);
    let coarser = fig12a_matched(3.5, 8);
    assert!(preset.caustic.pixels > 100, "{} pixels", preset.caustic.pixels);
    assert!(preset.caustic.nrmse < 0.03, "16 slabs: {}", preset.caustic.nrmse);
    assert!(
        preset.caustic.bias.abs() < 0.015,
        "16 slabs: bias {}",
        preset.caustic.bias
    );
    assert!(coarser.caustic.nrmse < 0.04, "8 slabs: {}", coarser.caustic.nrmse);
}

/// fig12b's waves and view, the statue removed and the floor 30 m down (its light all but
/// absorbed): what is left is the reflection mapping of the sky on the waves, the sun's
/// reflection, and the flat sea beyond the mesh to the horizon with the sky above it. Both
/// sides see the same mesh, normals and sky, so they agree closely. Measured (llvmpipe,
/// 160×120): relative RMSE 3.1e-4; before the reference let the sea beyond the mesh reach past
/// the far plane, a band of pixels under the horizon was black there (RMSE ≫ 1%). Asserted:
/// per-pixel relative RMSE < 2e-3, and no pixel black on either side.
#[test]
fn waves_and_the_sea_beyond_the_mesh_match_the_reference() {
    let mut scene = Scene::load("fig12b").unwrap();
    scene.objects.clear();
    if let waterlight::scene::Bottom::Constant { depth, .. } = &mut scene.bottom {
        *depth = 30.0;
    } else {
        panic!("fig12b's floor changed");
    }
    scene.set_size(160, 120).unwrap();
    let c = ctx();
    let gpu = SurfaceCaustics::new(&c, &scene).unwrap().render(&c).unwrap();
    let (_, r) = waterlight::reference::surface_caustics::render(&scene, false).unwrap();
    let nb = scene.bands.len();
    let (e, _) = rel_rmse(&gpu.spectral, &r, nb);
    assert!(e < 2e-3, "relative RMSE {e}");
    // Sky above the horizon, water under it: no pixel is black (the sea beyond the far plane,
    // just under the horizon, included).
    let row_dark = |v: &[f32], y: usize| {
        (0..160)
            .filter(|&x| v[(y * 160 + x) * nb..][..nb].iter().all(|&l| l <= 0.0))
            .count()
    };
    for y in 0..120 {
        assert_eq!(row_dark(&r, y), 0, "reference row {y} has black pixels");
        assert_eq!(row_dark(&gpu.spectral, y), 0, "GPU row {y} has black pixels");
    }
}

/// fig12b's statue under the water (its legs and base, 0.6 m down, seen through the waves in
/// front of it): the caustic irradiance under the matched comparison at 160 × 120 (8 × 8
/// sub-pixels), measured 5.1% (bias +0.9%, 85 pixels; the same with the 160 × 160-cell mesh the
/// preset had before, bias +0.8%; 320 × 240 with that mesh: 8.7%, 421 pixels); the lookup
/// alone 0.6%. Nearly every one of those pixels also reflects the statue's upper part: the
/// second render dims only the part under the water (`dimmed_below_water`), so the reflection
/// does not change between the two (with every albedo dimmed the reflection's change read as
/// +37% of caustic light; leaving those pixels out, as before, left none).
#[test]
fn fig12b_submerged_statue_caustics_match_the_reference() {
    use waterlight::reference::surface_caustics as rsc;
    let mut scene = Scene::load("fig12b").expect("preset");
    scene.set_size(160, 120).expect("size");
    let ctx = ctx();
    let m = rsc::matched_error(&scene, rsc::MatchedSettings::default(), &mut |s| {
        Ok(SurfaceCaustics::new(&ctx, s)?.render(&ctx)?.spectral)
    })
    .expect("matched error");
    eprintln!(
        "fig12b submerged: caustic {:.4} (bias {:.4}, {} px), radiance without glints {:.4}",
        m.caustic.nrmse, m.caustic.bias, m.caustic.pixels, m.image_nrmse_no_glints
    );
    assert!(m.caustic.pixels > 60, "{} pixels", m.caustic.pixels);
    assert!(m.caustic.nrmse < 0.07, "caustic irradiance: {}", m.caustic.nrmse);
    assert!(m.caustic.bias.abs() < 0.03, "caustic bias: {}", m.caustic.bias);
    assert!(m.image_nrmse_no_glints < 0.06, "radiance: {}", m.image_nrmse_no_glints);
}

/// fig12b's statue where the camera sees it directly above the water, against ray + light
/// tracing: direct sun (shadow map), sky, and the reflective caustics (§5.2: the reflected
/// volumes with §4.2's stencil passes, the volume model evaluated at the object point as in §4;
/// the reference traces the reflected sun rays and estimates their density on the statue).
/// Measured (llvmpipe, 160×120, 1e6 rays/m²): per-pixel relative RMSE 0.134, mean −1.4% over
/// 1154 pixels (0.132, −1.5% with the 160 × 160-cell mesh of before); with E interpolated on the front faces (the thesis's form, before the shading at
/// P) 0.438 and +2.9% — and the whole image at 320×240 went from 27.8% to 15.1% relative RMSE.
/// Asserted: RMSE < 0.16, means within 2.5%, > 1000 pixels.
#[test]
fn fig12b_statue_above_water_matches_the_reference() {
    use waterlight::reference::surface_caustics::{render_with, PixelKind, Settings};
    let mut scene = Scene::load("fig12b").unwrap();
    scene.set_size(160, 120).unwrap();
    let c = ctx();
    let gpu = SurfaceCaustics::new(&c, &scene).unwrap().render(&c).unwrap();
    let set = Settings {
        rays_per_m2: 1e6,
        radius: None,
        seed: 1,
    };
    let r = render_with(&scene, set, false).unwrap();
    let nb = scene.bands.len();
    let keep = |v: &[f32]| -> Vec<f32> {
        v.chunks(nb)
            .zip(&r.kind)
            .filter(|(_, k)| **k == PixelKind::ObjectAbove)
            .flat_map(|(p, _)| p.to_vec())
            .collect()
    };
    let (g, rr) = (keep(&gpu.spectral), keep(&r.spectral));
    let (rmse, bias) = rel_rmse(&g, &rr, nb);
    eprintln!(
        "fig12b statue above water: {} px, per-pixel relative RMSE {rmse}, mean bias {bias}",
        g.len() / nb
    );
    assert!(g.len() / nb > 1000, "{} pixels", g.len() / nb);
    assert!(bias.abs() < 0.025, "mean differs by {bias}");
    assert!(rmse < 0.16, "per-pixel relative RMSE {rmse}");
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
    let c = ctx();
    let p = SurfaceCaustics::new(&c, &scene).unwrap();
    c.set_profiling(true);
    let (profiled, stats) = p.render_detail(&c).unwrap();
    c.set_profiling(false);
    let (overlapped, _) = p.render_detail(&c).unwrap();
    assert!(stats.reflected_batches > 0, "{stats:?}");
    assert!(profiled.spectral.iter().any(|&v| v > 0.0));
    assert!(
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
    let ctx = ctx();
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

/// An OBJ file `name`.obj with `text` in a directory of its own, removed when dropped.
struct TempObj {
    dir: std::path::PathBuf,
    path: std::path::PathBuf,
}

impl TempObj {
    fn new(name: &str, text: &str) -> TempObj {
        let dir = std::env::temp_dir().join(format!("waterlight-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, text).expect("obj file");
        TempObj { dir, path }
    }
}

impl Drop for TempObj {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.dir).ok();
    }
}

/// A horizontal plate (0.5 m square, albedo 0.5) at `depth` under short waves (12 cm and 9 cm,
/// focusing ~0.3 m down), seen straight down through the surface by an orthographic camera that
/// sees only the plate; 8 slabs × 5 cm.
fn plate(depth: f32, obj: &std::path::Path) -> Scene {
    let text = format!(
        r#"
name = "plate"
pipeline = "surface_caustics"
[image]
width = 128
height = 128
[camera]
projection = "orthographic"
position = [0.0, 0.0, 1.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
height = 0.3
[sun]
zenith_deg = 30.0
azimuth_deg = 110.0
irradiance = 1.8
[sky]
model = "none"
[water]
type = "jerlov"
jerlov = "IB"
[surface]
kind = "waves"
min = [-0.6, -0.6]
max = [0.6, 0.6]
cells = [128, 128]
[[surface.waves]]
amplitude = 0.003
wavelength = 0.12
direction_deg = 60.0
[[surface.waves]]
amplitude = 0.002
wavelength = 0.09
direction_deg = 150.0
[bottom]
kind = "constant"
depth = 0.4
albedo = 0.5
[surface_caustics]
planes = 8
spacing = 0.05
slice_size = 512
floor_size = 256
shadow_map = 512
[[objects]]
model = "{}"
position = [0.0, 0.0, {}]
albedo = 0.5
[spectrum]
bands = 4
"#,
        obj.display(),
        -depth
    );
    Scene::from_toml(&text, "plate.toml").expect("scene")
}

/// The caustic on an object is continuous across a sample plane: each slab's caustic is its two
/// planes' interpolated in depth, so a plate 1 mm above the plane at 0.25 m (slab 4, its lower
/// plane) and 1 mm below it (slab 5, its upper plane) show the same pattern, while the pattern
/// itself changes with depth (the plate at 0.225 m, mid-slab). Measured (radiance, 4 × 4 pixel
/// blocks, relative RMSE): 0.249 vs 0.251 m 1.4%, 0.249 vs 0.225 m 47%; with one mid-plane a
/// slab (before) the two sides of the plane took the caustic 5 cm apart: 19.2% and 42.4%.
#[test]
fn caustic_is_continuous_across_a_sample_plane() {
    let obj = TempObj::new(
        "plate",
        "v -0.25 -0.25 0\nv 0.25 -0.25 0\nv 0.25 0.25 0\nv -0.25 0.25 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    );
    let ctx = ctx();
    let render = |depth: f32| {
        SurfaceCaustics::new(&ctx, &plate(depth, &obj.path))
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
    assert!(depthwise > 0.05, "the pattern changes with depth: {depthwise}");
    assert!(across < 0.02, "across the plane: {across}");
    assert!(across < 0.25 * depthwise, "across {across} vs with depth {depthwise}");
}

/// A vertical plate (0.6 m wide) standing in fig12b's water from the floor 0.6 m down to 0.3 m
/// above it, facing the camera and the low sun: its caustic irradiance under the matched
/// comparison, measured 1.0% (bias −0.1%, 106 pixels) and the same at every depth (GPU / reference
/// 0.994–1.000 in 5 cm bands). The reference launched its rays only where the submerged
/// *vertices* trace back to along the refracted sun; a face reaching down from above the water
/// has its vertices at the ends, and the plate's upper 0.4 m got no light in the reference
/// (GPU / reference 6.3 at 0.40–0.45 m, infinite above): now the waterline crossings count too.
#[test]
fn vertical_plate_through_the_surface_matches_the_reference() {
    use waterlight::reference::surface_caustics as rsc;
    let obj = TempObj::new(
        "vplate",
        "v -0.3 0 -0.6\nv 0.3 0 -0.6\nv 0.3 0 0.3\nv -0.3 0 0.3\nvn 0 -1 0\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    );
    let mut scene = Scene::load("fig12b").expect("preset");
    scene.objects[0].model = obj.path.display().to_string();
    scene.objects[0].scale = 1.0;
    scene.objects[0].position = glam::Vec3::new(0.0, 0.6, 0.0);
    scene.set_size(160, 120).expect("size");
    let ctx = ctx();
    let m = rsc::matched_error(&scene, rsc::MatchedSettings::default(), &mut |s| {
        Ok(SurfaceCaustics::new(&ctx, s)?.render(&ctx)?.spectral)
    })
    .expect("matched error");
    eprintln!(
        "vertical plate: caustic {:.4} (bias {:.4}, {} px)",
        m.caustic.nrmse, m.caustic.bias, m.caustic.pixels
    );
    assert!(m.caustic.pixels > 80, "{} pixels", m.caustic.pixels);
    assert!(m.caustic.nrmse < 0.02, "caustic irradiance: {}", m.caustic.nrmse);
    assert!(m.caustic.bias.abs() < 0.01, "caustic bias: {}", m.caustic.bias);
}
