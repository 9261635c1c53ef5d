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

#[test]
fn debug_ratio() {
    let ctx = ctx();
    for depth in [0.5f32, 1.0] {
        let scene = flat(depth, 30.0, "");
        let light = waterlight::scene::lighting::Lighting::new(&scene);
        let bands = Band::all(&scene, &light);
        let p = SurfaceCaustics::new(&ctx, &scene).expect("pipeline");
        let out = p.render(&ctx).expect("render");
        for (b, band) in bands.iter().enumerate() {
            eprintln!(
                "depth {depth} band {b} c {} ratio {}",
                band.under.c,
                out.spectral[600 * 4 + b] / closed_form(&scene, band, depth)
            );
        }
    }
}
