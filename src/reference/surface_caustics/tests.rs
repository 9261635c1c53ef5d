//! Closed forms and conservation laws the §5 reference must meet (each can fail: a wrong
//! normalisation, a missed Fresnel factor, a leaking shadow or a thread-dependent sum).
use glam::{Vec2, Vec3};

use super::*;
use crate::optics::interface::fresnel_reflectance;

const ISOTROPIC: &str = "type = \"custom\"\na = 0.08\nb = 0.04\nphase = \"isotropic\"";
const CLEAR: &str = "type = \"custom\"\na = 0.0\nb = 0.0\nphase = \"isotropic\"";

/// A scene looking straight down (orthographic, 1 m wide) on the mesh [−h, h]².
fn scene(half: f32, cells: usize, surface: &str, bottom: &str, water: &str, zenith: f32, extra: &str) -> Scene {
    let text = format!(
        r#"
name = "sc test"
pipeline = "surface_caustics"
[image]
width = 8
height = 6
[camera]
projection = "orthographic"
position = [0.0, 0.0, 3.0]
look_at = [0.0, 0.0, -1.0]
up = [0.0, 1.0, 0.0]
height = 0.5
[sun]
zenith_deg = {zenith}
azimuth_deg = 0.0
irradiance = 1.8
[sky]
model = "uniform"
radiance = 0.05
[water]
{water}
index = 1.34
[surface]
min = [-{half}, -{half}]
max = [{half}, {half}]
cells = [{cells}, {cells}]
{surface}
[bottom]
{bottom}
[spectrum]
bands = 3
{extra}
"#
    );
    Scene::from_toml(&text, "surface_caustics test scene").unwrap()
}

const FLAT: &str = "kind = \"flat\"";

fn floor(depth: f32) -> String {
    format!("kind = \"constant\"\ndepth = {depth}\nalbedo = 0.5")
}

/// An OBJ file holding the quad `c` (two triangles), in the temp folder.
fn quad(name: &str, c: [Vec3; 4]) -> String {
    let path = std::env::temp_dir().join(format!("waterlight-sc-{}-{name}.obj", std::process::id()));
    let mut s = String::new();
    for p in c {
        s += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    s += "f 1 2 3\nf 1 3 4\n";
    std::fs::write(&path, s).unwrap();
    let p = path.display().to_string();
    format!("[[objects]]\nmodel = \"{p}\"\nalbedo = 0.7\n")
}

fn plate(name: &str, lo: Vec2, hi: Vec2, z: f32) -> String {
    quad(
        name,
        [
            Vec3::new(lo.x, lo.y, z),
            Vec3::new(hi.x, lo.y, z),
            Vec3::new(hi.x, hi.y, z),
            Vec3::new(lo.x, hi.y, z),
        ],
    )
}

/// E0 cos θ T(θ) exp(−c D / cos θ′) per band: the sun on a horizontal plane D under flat water.
fn closed_form(scene: &Scene, depth: f32) -> Vec<f32> {
    let light = Lighting::new(scene);
    let th = scene.sun.zenith;
    Band::all(scene, &light)
        .iter()
        .map(|b| {
            let n = b.under.n;
            let ct = (1.0 - (th.sin() / n).powi(2)).sqrt();
            b.under.e_sun * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, n)) * (-b.under.c * depth / ct).exp()
        })
        .collect()
}

fn rel(a: f32, b: f32) -> f32 {
    (a - b).abs() / b.abs().max(1e-12)
}

fn set(rays: f32) -> Settings {
    Settings {
        rays_per_m2: rays,
        radius: None,
        seed: 7,
    }
}

/// (1) Flat water over a flat floor: the floor irradiance is the closed form, and the pixel
/// radiance is model.rs's formula evaluated by hand.
#[test]
fn flat_floor_closed_form_and_pixel() {
    let sc = scene(2.0, 8, FLAT, &floor(1.0), ISOTROPIC, 30.0, "");
    let expect = closed_form(&sc, 1.0);
    let pts: Vec<(Vec3, Vec3)> = [(0.0, 0.0), (0.3, -0.2), (-0.4, 0.35)]
        .iter()
        .map(|&(x, y)| (Vec3::new(x, y, -1.0), Vec3::Z))
        .collect();
    let e = caustic_irradiance(&sc, set(40_000.0), &pts).unwrap();
    for ep in &e {
        for (b, (&got, &want)) in ep.iter().zip(&expect).enumerate() {
            eprintln!("flat floor band {b}: E {got} vs {want}: {:.4}", rel(got, want));
            assert!(rel(got, want) < 0.02, "band {b}: floor E {got} vs closed form {want}");
        }
    }
    let out = render_with(&sc, set(40_000.0), false).unwrap();
    let light = Lighting::new(&sc);
    let bands = Band::all(&sc, &light);
    for (i, k) in out.kind.iter().enumerate() {
        assert_eq!(*k, PixelKind::Floor, "pixel {i}");
        for (b, band) in bands.iter().enumerate() {
            let u = &band.under;
            // Straight down: cos i = 1, the mirror sees the zenith sky, the path is 1 m.
            let r = fresnel_reflectance(1.0, 1.0, u.n);
            let sky = light.sky(Vec3::Z, u.lambda);
            let e_amb = u.e_amb0 * (-u.k_d * 1.0).exp();
            let l_floor = 0.5 / std::f32::consts::PI * (expect[b] + e_amb);
            let att = (-u.c * 1.0).exp();
            let l_w = 2.0 * u.iop.backscattering() / u.c * u.e_amb0 / std::f32::consts::PI;
            let want = r * sky + (1.0 - r) / (u.n * u.n) * (l_floor * att + l_w * (1.0 - att));
            let got = out.spectral[i * out.bands + b];
            eprintln!("flat pixel {i} band {b}: L {got} vs {want}: {:.4}", rel(got, want));
            assert!(rel(got, want) < 0.02, "pixel {i} band {b}: {got} vs {want}");
            assert!(rel(out.irradiance[i * out.bands + b], expect[b]) < 0.02);
        }
    }
}

/// (2) With c = 0 every refracted ray reaches the floor: the floor irradiance integrated over
/// the plane is the flux transmitted through the (wavy) surface, Σ Φ T.
#[test]
fn floor_receives_the_transmitted_flux() {
    let waves = "kind = \"waves\"\n[[surface.waves]]\namplitude = 0.02\nwavelength = 0.5\ndirection_deg = 20.0";
    let sc = scene(1.0, 64, waves, &floor(0.6), CLEAR, 30.0, "");
    let ctx = Context::new(&sc).unwrap();
    let (lo, hi) = (Vec2::splat(-2.0), Vec2::splat(2.0));
    let est = ctx.estimate(set(20_000.0), &[lo, hi]);
    let h = est.bins.h / 2.0;
    let n = ((hi - lo) / h).ceil();
    let mut total = [0.0f64; 3];
    let mut e = vec![0.0; 3];
    for j in 0..n.y as usize {
        for i in 0..n.x as usize {
            est.bins
                .irradiance(lo + h * Vec2::new(i as f32 + 0.5, j as f32 + 0.5), &mut e);
            for b in 0..3 {
                total[b] += e[b] as f64 * (h * h) as f64;
            }
        }
    }
    for (b, &t) in est.transmitted.iter().enumerate() {
        assert!(t > 0.0);
        eprintln!("energy band {b}: {:.6}", (total[b] - t) / t);
        assert!(
            ((total[b] - t) / t).abs() < 0.01,
            "band {b}: floor {} vs transmitted {t}",
            total[b]
        );
    }
}

/// (3) A sine wave focuses the light (max/mean > 1.5) but conserves it: the mean over whole
/// wavelengths is the flat-water value (c = 0).
#[test]
fn sine_wave_focuses_and_conserves() {
    let waves = "kind = \"waves\"\n[[surface.waves]]\namplitude = 0.03\nwavelength = 0.5\ndirection_deg = 0.0";
    let sc = scene(1.5, 192, waves, &floor(0.8), CLEAR, 30.0, "");
    let flat = closed_form(&sc, 0.8);
    let pts: Vec<(Vec3, Vec3)> = (0..100 * 20)
        .map(|k| {
            let (i, j) = (k % 100, k / 100);
            // x over two wavelengths [−0.5, 0.5), y over 0.4 m.
            (
                Vec3::new(-0.5 + (i as f32 + 0.5) * 0.01, -0.2 + j as f32 * 0.02, -0.8),
                Vec3::Z,
            )
        })
        .collect();
    let e = caustic_irradiance(&sc, set(40_000.0), &pts).unwrap();
    for b in 0..3 {
        let v: Vec<f32> = e.iter().map(|p| p[b]).collect();
        let mean = v.iter().sum::<f32>() / v.len() as f32;
        let max = v.iter().cloned().fold(0.0, f32::max);
        eprintln!(
            "sine band {b}: max/mean {} mean/flat-1 {:.4}",
            max / mean,
            mean / flat[b] - 1.0
        );
        assert!(max / mean > 1.5, "band {b}: max/mean {}", max / mean);
        assert!(rel(mean, flat[b]) < 0.03, "band {b}: mean {mean} vs flat {}", flat[b]);
    }
}

/// (4) Reflective caustics: flat water mirrors the sun onto a vertical wall above it with
/// E = E0 R(θs) cos α, α between the reflected ray and the wall's normal.
#[test]
fn wall_receives_the_reflected_sun() {
    let wall = quad(
        "wall",
        [
            Vec3::new(-1.0, -0.5, 0.1),
            Vec3::new(-1.0, 0.5, 0.1),
            Vec3::new(-1.0, 0.5, 1.1),
            Vec3::new(-1.0, -0.5, 1.1),
        ],
    );
    let sc = scene(2.0, 8, FLAT, "kind = \"infinite\"", ISOTROPIC, 45.0, &wall);
    let ctx = Context::new(&sc).unwrap();
    let est = ctx.estimate(set(40_000.0), &[]);
    let s = ctx.light.sun_dir;
    let r = Vec3::new(-s.x, -s.y, s.z);
    let cos_a = -r.dot(Vec3::X);
    let mut e = vec![0.0; 3];
    for p in [
        Vec3::new(-1.0, 0.0, 0.6),
        Vec3::new(-1.0, 0.2, 0.4),
        Vec3::new(-1.0, -0.25, 0.85),
    ] {
        est.reflected.irradiance(p, Vec3::X, &mut e);
        for (b, band) in ctx.bands.iter().enumerate() {
            let want = band.under.e_sun * band.reflectance(s.z) * cos_a;
            eprintln!("wall {p} band {b}: {} vs {want}: {:.4}", e[b], rel(e[b], want));
            assert!(rel(e[b], want) < 0.03, "{p} band {b}: {} vs {want}", e[b]);
        }
        // The back of the wall gets nothing.
        est.reflected.irradiance(p, -Vec3::X, &mut e);
        assert!(e.iter().all(|&v| v == 0.0));
    }
    // The wall seen directly shows it: E_refl is in the radiance.
    let direct = ctx.bands[0].above_water(0.7, ctx.bands[0].under.e_sun * (Vec3::X.dot(s)), 0.0);
    let mut l = vec![0.0; 3];
    let mut er = vec![0.0; 3];
    let mut ec = vec![0.0; 3];
    let k = ctx.shade(&est, Vec3::new(0.0, 0.0, 0.6), -Vec3::X, &mut l, &mut ec, &mut er);
    assert_eq!(k, PixelKind::ObjectAbove);
    let with = ctx.bands[0].above_water(0.7, ctx.bands[0].under.e_sun * (Vec3::X.dot(s)), er[0]);
    assert!(er[0] > 0.0 && rel(l[0], with) < 1e-5 && l[0] > direct);
}

/// (5) Objects shadow: a plate above the water leaves the floor behind it dark, a plate
/// under the water gets the closed form on its top and shadows the floor too.
#[test]
fn plates_shadow_the_floor() {
    let zenith = 20.0f32;
    let above = plate("above", Vec2::new(-0.25, -0.25), Vec2::new(0.25, 0.25), 0.3);
    let below = plate("below", Vec2::new(1.0, -0.25), Vec2::new(1.5, 0.25), -0.3);
    let sc = scene(2.5, 8, FLAT, &floor(0.8), ISOTROPIC, zenith, &(above + &below));
    let s = Lighting::new(&sc).sun_dir;
    let t = crate::surface_caustics::model::refracted_sun(s, 1.34);
    let drift = |dz_air: f32, dz_water: f32| -(s / s.z).truncate() * dz_air + (t / -t.z).truncate() * dz_water;
    let shadow_a = drift(0.3, 0.8).extend(-0.8);
    let shadow_b = (Vec2::new(1.25, 0.0) + drift(0.0, 0.5)).extend(-0.8);
    let pts = [
        (shadow_a, Vec3::Z),
        (shadow_b, Vec3::Z),
        (Vec3::new(1.25, 0.0, -0.3), Vec3::Z),
        (Vec3::new(0.5, 1.2, -0.8), Vec3::Z),
        // The under side of the plate under water.
        (Vec3::new(1.25, 0.0, -0.3), -Vec3::Z),
    ];
    let e = caustic_irradiance(&sc, set(40_000.0), &pts).unwrap();
    let (top, bottom) = (closed_form(&sc, 0.3), closed_form(&sc, 0.8));
    for b in 0..3 {
        assert_eq!(e[0][b], 0.0, "floor behind the plate above the water");
        assert_eq!(e[1][b], 0.0, "floor behind the plate under the water");
        eprintln!(
            "plates band {b}: top {:.4} floor {:.4}",
            rel(e[2][b], top[b]),
            rel(e[3][b], bottom[b])
        );
        assert!(rel(e[2][b], top[b]) < 0.03, "plate top {} vs {}", e[2][b], top[b]);
        assert!(
            rel(e[3][b], bottom[b]) < 0.02,
            "open floor {} vs {}",
            e[3][b],
            bottom[b]
        );
        assert_eq!(e[4][b], 0.0, "the plate's under side");
    }
}

/// (6) The light tracing gives the same bits on 1 and 3 threads.
#[test]
fn deterministic_across_threads() {
    let waves = "kind = \"waves\"\n[[surface.waves]]\namplitude = 0.02\nwavelength = 0.6\ndirection_deg = 30.0";
    let obj = "[[objects]]\nmodel = \"teapot\"\nposition = [0.0, 0.0, -0.5]\nscale = 0.1\nalbedo = 0.6";
    let sc = scene(1.0, 32, waves, &floor(0.5), ISOTROPIC, 30.0, obj);
    let ctx = Context::new(&sc).unwrap();
    let pts = [Vec2::splat(-1.5), Vec2::splat(1.5)];
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| ctx.estimate(set(10_000.0), &pts))
    };
    let (a, b) = (on(1), on(3));
    assert!(a.under.len() > 100, "deposits on the teapot: {}", a.under.len());
    assert_eq!(a.under.len(), b.under.len());
    assert_eq!(a.bins.total(), b.bins.total());
    assert_eq!(a.transmitted, b.transmitted);
    let (mut ea, mut eb) = (vec![0.0; 3], vec![0.0; 3]);
    let mut lit = 0;
    for k in 0..64 {
        // Around the teapot's body (radius about 0.2 m, centre 0.15 m above its base).
        let phi = k as f32 * std::f32::consts::TAU / 64.0;
        let n = Vec3::new(phi.cos(), phi.sin(), 0.3).normalize();
        let p = Vec3::new(0.0, 0.0, -0.35) + Vec3::new(phi.cos(), phi.sin(), 0.0) * 0.2;
        a.under.irradiance(p, n, &mut ea);
        b.under.irradiance(p, n, &mut eb);
        assert_eq!(ea, eb);
        lit += (ea[0] > 0.0) as usize;
        a.bins.irradiance(p.truncate() * 4.0, &mut ea);
        b.bins.irradiance(p.truncate() * 4.0, &mut eb);
        assert_eq!(ea, eb);
    }
    assert!(lit > 0, "no query point met the teapot's deposits");
}

/// The surface's reflected term is `reference::above_water::reflected` (Fresnel once): deep
/// water, no objects, glitter on.
#[test]
fn reflection_matches_above_water_reference() {
    let waves = "kind = \"waves\"\nslope_variance = 0.01\n[[surface.waves]]\namplitude = 0.05\nwavelength = 1.3\ndirection_deg = 10.0";
    let sc = scene(2.0, 64, waves, "kind = \"infinite\"", ISOTROPIC, 40.0, "");
    let ctx = Context::new(&sc).unwrap();
    let est = ctx.estimate(set(100.0), &[]);
    let aw = crate::above_water::physics::BandOptics::all(&sc, &ctx.light);
    let (mut l, mut e, mut er) = (vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]);
    for k in 0..20 {
        let o = Vec3::new(-0.5 + 0.05 * k as f32, 0.1, 2.0);
        let d = Vec3::new(-0.6, 0.1 * k as f32 / 20.0, -0.8).normalize();
        assert_eq!(ctx.shade(&est, o, d, &mut l, &mut e, &mut er), PixelKind::Deep);
        let hit = ctx.mesh.intersect(o, d, 0.0).unwrap();
        let n = hit.normal;
        for (b, band) in ctx.bands.iter().enumerate() {
            let r = fresnel_reflectance(-d.dot(n), 1.0, band.under.n);
            let refl = crate::reference::above_water::reflected(&ctx.light, &aw[b], d, n, 0.01);
            let want = refl + (1.0 - r) / (band.under.n * band.under.n) * band.water_colour;
            assert!(rel(l[b], want) < 1e-4, "ray {k} band {b}: {} vs {want}", l[b]);
        }
    }
}
