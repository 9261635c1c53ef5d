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
    let ctx = ctx();
    let scene = flat(0.5, 30.0, "");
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
                "band {b} pixel {px}: {got} vs closed form {want}"
            );
        }
    }
}

/// A small wavy scene: the teapot on the floor 0.4 m deep (submerged) or, with `z` = −0.15,
/// standing half out of the water; camera above looking down at 45°.
fn wavy(teapot_z: f32, planes: usize, spacing: f32) -> Scene {
    let text = format!(
        r#"
name = "wavy"
pipeline = "surface_caustics"
[image]
width = 64
height = 48
[camera]
position = [0.0, -1.1, 1.0]
look_at = [0.0, 0.0, -0.3]
fov_deg = 40.0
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

/// The submerged teapot through the waves against ray + light tracing: the mean agrees to
/// 0.15% (measured), per pixel the caustic network differs by 13–14% (the GPU's network is
/// sharp where the reference's density estimate blurs it over ~1 cm, and the slices place
/// steep faces at their slab's mid-plane).
#[test]
fn submerged_teapot_matches_the_reference() {
    let (rmse, bias) = vs_reference(&wavy(-0.4, 8, 0.05));
    eprintln!("submerged teapot: per-pixel relative RMSE {rmse}, mean bias {bias}");
    assert!(bias.abs() < 0.01, "mean differs by {bias}");
    assert!(rmse < 0.16, "per-pixel relative RMSE {rmse}");
}

/// The teapot half out of the water: direct view, reflection, shadow on the water.
#[test]
fn emerging_teapot_matches_the_reference() {
    let (rmse, bias) = vs_reference(&wavy(-0.15, 8, 0.05));
    eprintln!("emerging teapot: per-pixel relative RMSE {rmse}, mean bias {bias}");
    assert!(bias.abs() < 0.01, "mean differs by {bias}");
    assert!(rmse < 0.16, "per-pixel relative RMSE {rmse}");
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
    p.set_scene(&start).expect("frame 0");
    p.render(&ctx).expect("render");
    p.set_scene(&again).expect("frame 40");
    assert_eq!(
        p.render(&ctx).expect("render").spectral,
        one,
        "same image after other frames"
    );
}
