//! §4 under water, tier: closed forms and exact properties. Under a flat surface the floor's
//! irradiance, the shafts and the dumped sample-plane maps against closed forms, the
//! reference's caustic radiance against its closed form, shadows, flux conservation in the
//! plane maps, and model errors (the figure-8 presets against the reference:
//! `underwater_presets.rs`).
use glam::Vec3;
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::reference::underwater::{render_with, Settings};
use waterlight::scene::models;
use waterlight::scene::{Method, Scene};
use waterlight::underwater::Underwater;
use waterlight::water_light::BandOptics;

mod common;
use common::*;

/// `tests/scenes/underwater_flat.toml` (under a flat surface, an orthographic camera 1 m above
/// a flat floor 4 m deep, looking down) with `water` (its lines but the index, 1.34) and the
/// tables `extra`.
fn flat_scene(water: &str, extra: &str) -> Scene {
    scene_with("underwater_flat", &format!("[water]\n{water}\nindex = 1.34\n{extra}"))
}

const CUSTOM: &str = "type = \"custom\"\na = 0.08\nb = 0.04\nphase = \"isotropic\"";

/// The reference's caustic radiance, each light-traced hit's radiance averaged over its pixel,
/// against the closed form L = (ρ/π) E e^{−c t} on a flat floor under a flat surface (E of
/// [`closed_form`], t the viewing distance along each pixel's centre ray): for an orthographic
/// and a perspective camera (where each hit's cover of the image plane, cos θ / (l² (ω̂·f̂)³),
/// varies across the pixel), on `tests/scenes/underwater_flat_small.toml`. At 100 000 rays per
/// m² the stratified rays' noise leaves the means within 0.3% and each pixel within 2%.
#[test]
fn flat_floor_caustic_radiance_matches_the_closed_form() {
    for camera in [
        "",
        "[camera]\nprojection = \"perspective\"\nposition = [0.0, 0.0, -3.0]\nlook_at = [0.3, 0.4, -4.0]\nup = [0.0, 1.0, 0.0]\nfov_deg = 40.0",
    ] {
        let scene = scene_with("underwater_flat_small", camera);
        let e = closed_form(&scene);
        let light = waterlight::scene::lighting::Lighting::new(&scene);
        let c: Vec<f32> = BandOptics::all(&scene, &light).iter().map(|b| b.c).collect();
        let set = Settings {
            rays_per_m2: 100_000.0,
            ..Settings::default()
        };
        let (cpu, _) = render_with(&scene, set, false, CAUSTICS).unwrap();
        let (w, h) = (16, 12);
        let (mut ratio, mut sq) = (0.0f64, 0.0f64);
        for y in 0..h {
            for x in 0..w {
                let (o, d) = scene.camera.ray(x as f32, y as f32, w, h);
                let t = (-4.0 - o.z) / d.z;
                for b in 0..3 {
                    let want = 0.5 / std::f32::consts::PI * e[b] * (-c[b] * t).exp();
                    let r = cpu[(y * w + x) * 3 + b] / want;
                    ratio += r as f64;
                    sq += ((r - 1.0) as f64).powi(2);
                }
            }
        }
        let n = (w * h * 3) as f64;
        let (mean, rms) = (ratio / n, (sq / n).sqrt());
        eprintln!("{camera:?}: reference / closed form: mean {mean:.4}, per pixel {rms:.4}");
        assert!((mean - 1.0).abs() < 0.003, "mean reference / closed form {mean}");
        assert!(rms < 0.02, "per-pixel relative RMS {rms}");
    }
}

/// E = E_sun cos θ T(θ) exp(−c D / cos θ′): the sun's irradiance on a flat floor at depth D
/// under a flat surface (θ the sun's zenith angle, θ′ refracted, T Fresnel transmittance).
fn closed_form(scene: &Scene) -> Vec<f32> {
    let light = waterlight::scene::lighting::Lighting::new(scene);
    let (th, d) = (scene.sun.zenith, 4.0f32);
    BandOptics::all(scene, &light)
        .iter()
        .map(|b| {
            let cos_t = (1.0 - (th.sin() / b.n).powi(2)).sqrt();
            b.e_sun * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, b.n)) * (-b.c * d / cos_t).exp()
        })
        .collect()
}

#[test]
fn flat_floor_irradiance_matches_the_closed_form() {
    let scene = flat_scene(CUSTOM, "");
    let want = closed_form(&scene);
    let c = ctx();
    let (_, gpu) = Underwater::new(&c, &scene).unwrap().render_parts(&c, CAUSTICS).unwrap();
    for px in gpu.chunks(3) {
        for (g, w) in px.iter().zip(&want) {
            assert!((g - w).abs() < 2e-3 * w, "GPU {g} vs closed form {w}");
        }
    }
    let set = Settings {
        rays_per_m2: 60_000.0,
        ..Settings::default()
    };
    let (_, cpu) = render_with(&scene, set, false, CAUSTICS).unwrap();
    let mean: Vec<f32> = (0..3)
        .map(|b| cpu.iter().skip(b).step_by(3).sum::<f32>() / (48.0 * 36.0))
        .collect();
    for (m, w) in mean.iter().zip(&want) {
        assert!((m - w).abs() < 0.01 * w, "reference mean {m} vs closed form {w}");
    }
}

#[test]
fn no_scattering_no_shafts() {
    let scene = flat_scene("type = \"custom\"\na = 0.1\nb = 0.0\nphase = \"isotropic\"", "");
    let c = ctx();
    let (r, _) = Underwater::new(&c, &scene).unwrap().render_parts(&c, SHAFTS).unwrap();
    assert!(r.spectral.iter().all(|&v| v.abs() < 1e-9), "shafts with b = 0");
    let scene = flat_scene(CUSTOM, "");
    let (r, _) = Underwater::new(&c, &scene).unwrap().render_parts(&c, SHAFTS).unwrap();
    assert!(
        r.spectral.iter().all(|&v| v > 0.0),
        "shafts with b > 0 everywhere in the lit water"
    );
}

/// Shafts under a flat surface in isotropic water: the closed form
/// ∫₀^L β E_⊥(z) e^{−c s} ds along the vertical ray down to the floor, E_⊥(z) = E′ e^{−c |z|/cos θ′}.
#[test]
fn flat_shafts_match_the_closed_form() {
    let scene = flat_scene(CUSTOM, "");
    let c = ctx();
    let (r, _) = Underwater::new(&c, &scene).unwrap().render_parts(&c, SHAFTS).unwrap();
    let light = waterlight::scene::lighting::Lighting::new(&scene);
    let th = scene.sun.zenith;
    for (b, o) in BandOptics::all(&scene, &light).iter().enumerate() {
        let cos_t = (1.0 - (th.sin() / o.n).powi(2)).sqrt();
        let e0 = o.e_sun * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, o.n)) / cos_t;
        let beta = o.iop.b / (4.0 * std::f32::consts::PI);
        // From the eye at depth 3 down to the floor at 4: depth 3 + s.
        let n = 10_000;
        let want: f32 = (0..n)
            .map(|k| {
                let s = (k as f32 + 0.5) / n as f32;
                beta * e0 * (-o.c * (3.0 + s) / cos_t).exp() * (-o.c * s).exp() / n as f32
            })
            .sum();
        let got = r.spectral[(18 * 48 + 24) * 3 + b];
        assert!((got - want).abs() < 0.01 * want, "band {b}: {got} vs {want}");
    }
}

#[test]
fn shadowed_floor_gets_no_caustic() {
    let obj = "[[objects]]\nmodel = \"teapot\"\nposition = [0.3, 0.0, -4.0]\nscale = 0.2\nalbedo = 0.5";
    let mut scene = flat_scene(CUSTOM, obj);
    scene.sun.zenith = 70f32.to_radians();
    let c = ctx();
    let (_, gpu) = Underwater::new(&c, &scene).unwrap().render_parts(&c, CAUSTICS).unwrap();
    let teapot = models::load(&scene.objects[0]).unwrap();
    let tris: Vec<[Vec3; 3]> = teapot
        .indices
        .chunks(3)
        .map(|t| [0, 1, 2].map(|k| teapot.positions[t[k] as usize]))
        .collect();
    let light = waterlight::scene::lighting::Lighting::new(&scene);
    let r = waterlight::optics::interface::refract(-light.sun_dir, Vec3::Z, 1.0 / 1.34).unwrap(); // n_path = 1.34
    let hits = |o: Vec3, d: Vec3| tris.iter().any(|t| ray_hits(o, d, t));
    let (mut shadowed, mut lit) = (0, 0);
    let want = closed_form(&scene);
    for y in 0..36 {
        for x in 0..48 {
            let (o, d) = scene.camera.ray(x as f32, y as f32, 48, 36);
            if hits(o, d) {
                continue; // the teapot itself
            }
            let p = o + d * ((o.z + 4.0) / -d.z);
            // Inside the shadow with a margin: the rays from 4 nearby floor points all blocked.
            let around = [
                Vec3::ZERO,
                Vec3::X * 0.06,
                -Vec3::X * 0.06,
                Vec3::Y * 0.06,
                -Vec3::Y * 0.06,
            ];
            let blocked = around.iter().filter(|&&q| hits(p + q + Vec3::Z * 1e-3, -r)).count();
            let e = gpu[(y * 48 + x) * 3 + 1];
            if blocked == 5 {
                shadowed += 1;
                assert!(e == 0.0, "shadowed floor pixel ({x},{y}) has caustic {e}");
            } else if blocked == 0 {
                lit += 1;
                assert!(
                    (e - want[1]).abs() < 2e-3 * want[1],
                    "lit floor pixel ({x},{y}): {e} vs {}",
                    want[1]
                );
            }
        }
    }
    assert!(shadowed > 20 && lit > 500, "shadowed {shadowed}, lit {lit}");
}

fn ray_hits(o: Vec3, d: Vec3, p: &[Vec3; 3]) -> bool {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-12 {
        return false;
    }
    let tv = o - p[0];
    let u = tv.dot(pv) / det;
    let qv = tv.cross(e1);
    let v = d.dot(qv) / det;
    (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0 && e2.dot(qv) / det > 0.0
}

#[test]
fn model_errors_name_the_file() {
    let obj = "[[objects]]\nmodel = \"/no/such/dir/statue.obj\"";
    let scene = flat_scene(CUSTOM, obj);
    let c = ctx();
    let e = Underwater::new(&c, &scene).err().expect("missing model").to_string();
    assert!(e.contains("/no/such/dir/statue.obj"), "{e}");
    let dir = std::env::temp_dir().join(format!("waterlight-uw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("broken.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let scene = flat_scene(CUSTOM, &format!("[[objects]]\nmodel = \"{}\"", bad.display()));
    let e = Underwater::new(&c, &scene).err().expect("broken model").to_string();
    assert!(e.contains("broken.obj"), "{e}");
    let good = dir.join("tri.obj");
    std::fs::write(&good, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let spec = waterlight::scene::ObjectSpec {
        model: good.display().to_string(),
        position: Vec3::new(0.0, 0.0, -2.0),
        scale: 2.0,
        rotation: Vec3::ZERO,
        albedo: 0.5,
        albedo_below_water: None,
    };
    let m = models::load(&spec).unwrap();
    assert_eq!(m.triangle_count(), 1);
    assert_eq!(m.positions[1], Vec3::new(2.0, 0.0, -2.0));
    assert!((m.normals[0] - Vec3::Z).length() < 1e-6);
    std::fs::remove_dir_all(&dir).ok();
}

/// `--dump-caustics` under a flat surface: on every sample plane k the irradiance map equals the
/// closed form E0 cos θs T(θs) exp(−c d_k / cos θt) inside the lit region (the surface grid
/// shifted by d_k tan θt away from the sun), to float precision; the EXR files hold the same
/// numbers as the in-memory maps.
#[test]
fn dumped_plane_irradiance_matches_the_closed_form() {
    let scene = flat_scene(CUSTOM, "");
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let (maps, (lo, hi), [w, h]) = p.plane_irradiance(&c).unwrap();
    assert_eq!(maps.len(), 9);
    let light = waterlight::scene::lighting::Lighting::new(&scene);
    let bands = BandOptics::all(&scene, &light);
    let th = scene.sun.zenith;
    let texel = (hi - lo) / glam::Vec2::new(w as f32, h as f32);
    let nb = bands.len();
    let mut checked = 0;
    for (k, map) in maps.iter().enumerate() {
        let d = 0.5 * (k + 1) as f32;
        for (b, o) in bands.iter().enumerate() {
            let sin_t = th.sin() / o.n;
            let cos_t = (1.0 - sin_t * sin_t).sqrt();
            let want = o.e_sun * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, o.n)) * (-o.c * d / cos_t).exp();
            let shift = -d * sin_t / cos_t; // the sun at azimuth 0: light travels toward −x
            for y in 0..h {
                for x in 0..w {
                    let q = glam::Vec2::new(lo.x + (x as f32 + 0.5) * texel.x, hi.y - (y as f32 + 0.5) * texel.y);
                    let inside = (q.x - shift).abs() < 8.0 - 2.0 * texel.x && q.y.abs() < 8.0 - 2.0 * texel.y;
                    let outside = (q.x - shift).abs() > 8.0 + 2.0 * texel.x || q.y.abs() > 8.0 + 2.0 * texel.y;
                    let e = map[(y * w + x) * nb + b];
                    if inside {
                        assert!(
                            (e - want).abs() < 1e-4 * want,
                            "plane {} band {b} ({x},{y}): {e} vs {want}",
                            k + 1
                        );
                        checked += 1;
                    } else if outside {
                        assert!(e == 0.0, "plane {} ({x},{y}) outside the lit region: {e}", k + 1);
                    }
                }
            }
        }
    }
    assert!(checked > 9 * 3 * 3000, "{checked} texels checked");
    // The files: whole, the same numbers.
    let dir = std::env::temp_dir().join(format!("waterlight-dump-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    p.dump_caustics(&c, &dir).unwrap();
    let img = exr::prelude::read_all_flat_layers_from_file(dir.join("plane_03.exr")).unwrap();
    let layer = &img.layer_data[0];
    assert_eq!((layer.size.width(), layer.size.height()), (w, h));
    let names: Vec<String> = layer.channel_data.list.iter().map(|c| c.name.to_string()).collect();
    for (b, lambda) in scene.bands.centres.iter().enumerate() {
        let name = format!("E_{lambda:.1}nm");
        let ch = layer.channel_data.list.iter().find(|c| c.name.to_string() == name);
        let Some(exr::prelude::FlatSamples::F32(v)) = ch.map(|c| &c.sample_data) else {
            panic!("plane_03.exr lacks {name}: {names:?}")
        };
        assert!(v.iter().enumerate().all(|(i, &e)| e == maps[2][i * nb + b]));
    }
    let objects = exr::prelude::read_all_flat_layers_from_file(dir.join("objects.exr")).unwrap();
    let names: Vec<String> = objects.layer_data[0]
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    for n in ["X", "Y", "Z", "covered"] {
        assert!(names.iter().any(|c| c == n), "objects.exr lacks {n}: {names:?}");
    }
    let files = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(
        files,
        9 + 2,
        "plane_01..09.exr, planes.json, objects.exr and nothing else"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Flux conservation in the dumped plane maps: with c = 0 under a wavy surface that focuses the
/// light, Σ E_h × texel area on every plane equals the flux transmitted through the surface,
/// Σ_volumes Φ · mean T_v (within 1%).
#[test]
fn dumped_plane_flux_equals_the_transmitted_flux() {
    let waves = "[surface]\nkind = \"waves\"\nmin = [-8.0, -8.0]\nmax = [8.0, 8.0]\ncells = [32, 32]\n\
                 [[surface.waves]]\namplitude = 0.05\nwavelength = 3.1\ndirection_deg = 80.0\n\
                 [[surface.waves]]\namplitude = 0.03\nwavelength = 2.3\ndirection_deg = 20.0\n";
    let water = "type = \"custom\"\na = 0.0\nb = 0.0\nphase = \"isotropic\"";
    let scene = flat_scene(water, waves);
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let (maps, (lo, hi), [w, h]) = p.plane_irradiance(&c).unwrap();
    let texel_area = (hi - lo).x * (hi - lo).y / (w * h) as f32;
    let vols = p.volumes();
    let nb = scene.bands.len();
    for b in 0..nb {
        let transmitted: f64 = (0..vols.volume_count())
            .map(|t| {
                let tv = vols.volume_triangle(t).map(|v| vols.transmittance(v as usize, b));
                vols.flux(t, b) as f64 * (tv.iter().sum::<f32>() / 3.0) as f64
            })
            .sum();
        for (k, map) in maps.iter().enumerate() {
            let on_plane: f64 = (0..w * h).map(|i| map[i * nb + b] as f64).sum::<f64>() * texel_area as f64;
            let ratio = on_plane / transmitted;
            assert!(
                (ratio - 1.0).abs() < 0.01,
                "plane {} band {b}: flux {on_plane} vs {transmitted}",
                k + 1
            );
        }
    }
    let clamped = (0..vols.volume_count()).any(|t| (1..vols.level_count()).any(|k| vols.is_clamped(t, k)));
    let focused =
        (0..vols.volume_count()).any(|t| vols.signed_area(t, vols.level_count() - 1) < 0.5 * vols.signed_area(t, 0));
    assert!(
        focused && !clamped,
        "the waves should focus (a cross-section halved) without the clamp"
    );
}

/// `tests/scenes/underwater_three_sines.toml` (three sines repeating every 8 m, one period seen
/// straight down at 512 × 512) with the floor `depth` metres down and the waves translated by
/// `shift` (metres): h = A sin(k·(x − shift)), so each wave's phase is −k·shift; rendered by
/// `method`.
fn three_sines(depth: f32, shift: [f32; 2], method: Method) -> Scene {
    // Wave vectors (2π/8 m)·n: the file's wavelengths 2, 1.6 and 8/√8 m along 0°, 90°, 45°.
    let waves = [
        ([4.0, 0.0], "2.0", "0.0"),
        ([0.0, 5.0], "1.6", "90.0"),
        ([2.0, 2.0], "2.8284271", "45.0"),
    ];
    let mut surface =
        String::from("[surface]\nkind = \"waves\"\nmin = [-8.0, -8.0]\nmax = [8.0, 8.0]\ncells = [128, 128]\n");
    for (n, wavelength, direction) in waves {
        let phase = (-360.0f32 / 8.0 * (n[0] * shift[0] + n[1] * shift[1])).rem_euclid(360.0);
        surface += &format!(
            "[[surface.waves]]\namplitude = 0.04\nwavelength = {wavelength}\ndirection_deg = {direction}\nphase_deg = {phase}\n"
        );
    }
    let bottom = format!("[bottom]\nkind = \"constant\"\ndepth = {depth}\nalbedo = 0.5\n");
    scene_with(
        "underwater_three_sines",
        &format!("method = \"{method}\"\n{surface}{bottom}"),
    )
}

/// Flux at any depth (issue #18), the corrected method (the cross-section at each point's
/// depth, `water_light::caustics`, "Shading at P"): with no absorption or scattering the floor's mean caustic
/// irradiance over a period of the waves is the flux the surface transmits per unit horizontal
/// area ([`transmitted_flux_per_area`]), whether the floor lies on a sample plane (5.0 m) or
/// between two (4.75 and 5.25 m), on [`three_sines`]: waves that focus the sun into a caustic
/// network near 4–5 m. The mean is over four translations of the waves: the point samples of
/// the sharp lines scatter one translation's mean by up to 0.8%. Within 1%; measured 1.0016,
/// 0.9998, 0.9985. And point for point at 4.75 m the stencil passes deliver the volume model
/// (`reference::underwater::volume_caustics`, the model evaluated exactly at each pixel's floor
/// point): relative RMSE under 1%, means within 0.1% (measured 8e-8 and 1.00000). Both fail
/// when the stencil passes draw a sub-volume's own 8 triangles instead of the convex hull of
/// its corners (`water_light::caustics`, "Stencil surface"): the points in the slivers between
/// those triangles and the sub-volume's ruled sides, and in the wrongly wound part of a slab
/// holding a focus, got no light — 0.955, 0.978, 0.948 of the flux, and against the model
/// relative RMSE 0.53, means 0.959 at 4.75 m, the loss in the bright lines.
#[test]
fn floor_between_planes_gets_the_transmitted_flux() {
    let c = ctx();
    let shifts = [[0.0, 0.0], [2.5, 1.3], [5.1, 6.2], [0.7, 3.9]];
    let mean = |v: &[f32]| v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
    for depth in [4.25, 4.75, 5.0, 5.25] {
        let mut ratio = 0.0;
        for (i, &shift) in shifts.iter().enumerate() {
            let scene = three_sines(depth, shift, Method::Corrected);
            let (_, e) = Underwater::new(&c, &scene).unwrap().render_parts(&c, CAUSTICS).unwrap();
            ratio += mean(&e) / transmitted_flux_per_area(&scene) / shifts.len() as f64;
            if depth == 4.75 && i == 0 {
                let want = waterlight::reference::underwater::volume_caustics(&scene).unwrap();
                let (err, means) = (rel_rmse(&e, &want), mean(&e) / mean(&want));
                eprintln!("floor at {depth} m: against the volume model relative RMSE {err:.2e}, means {means:.5}");
                let test = "floor_between_planes_gets_the_transmitted_flux";
                let images = || spectra(&scene, &e, &want);
                assert_images!(
                    test,
                    images(),
                    err < 0.01,
                    "relative RMSE {err} against the volume model"
                );
                assert_images!(
                    test,
                    images(),
                    (means - 1.0).abs() < 1e-3,
                    "means {means} against the volume model"
                );
            }
        }
        eprintln!("floor at {depth} m: mean irradiance / transmitted flux {ratio:.4}");
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "floor at {depth} m: {ratio} of the transmitted flux"
        );
    }
}

/// The flux that the thesis's interpolation of the corner intensities through each sub-volume
/// (`water_light::caustics`, "Shading at P") delivers to a horizontal floor at `depth` on
/// `scene`, per unit horizontal area: Σ over the volumes of the slab holding the depth of
/// `SlabTerms::flux_through` (the interpolant integrated over the cross-section), over the
/// mesh's horizontal area; one band. The waves repeat twice over the mesh each way, so this is
/// the mean over one period too.
fn interpolated_flux_per_area(scene: &Scene, depth: f32, exact: bool) -> f64 {
    let light = waterlight::scene::lighting::Lighting::new(scene);
    let bands = BandOptics::all(scene, &light);
    let (mesh, vols) = waterlight::underwater::volumes(scene, &bands, &light).unwrap();
    let s = vols
        .planes()
        .iter()
        .position(|&d| d >= depth)
        .expect("a plane under the floor");
    let flux: f64 = (0..vols.volume_count())
        .map(|t| {
            let terms = waterlight::water_light::caustics::slab_terms(&vols, t, s, 0);
            terms.flux_through(-depth, [0.0; 4], exact)[0] as f64
        })
        .sum();
    let extent = mesh.max - mesh.min;
    flux / (extent.x * extent.y) as f64
}

/// The thesis method's flux at depth (issue #18 §1, #23): it interpolates the corners'
/// intensities linearly in depth through a sub-volume, where the cross-section's area — and so
/// 1/E — is quadratic, so on [`three_sines`] the floor between the sample planes gets more or
/// less than the surface transmits, most near the foci (4–5 m); on a plane (5.0 m) both methods
/// agree. Asserted: at each depth the GPU's mean over the four translations is within 1% of
/// what the interpolant delivers by the CPU's closed form ([`interpolated_flux_per_area`]), and
/// the corrected method's closed form gives the transmitted flux within 0.2% (an independent
/// check of the closed form: measured 0.9991–0.9997); the thesis's levels, measured (GPU /
/// transmitted; the CPU's interpolant 1.0513, 1.1062, 0.9994, 1.1552): 4.25 m 1.0511, 4.75 m
/// 1.1096, 5.0 m 0.9998, 5.25 m 1.1578 — pinned within ±0.01 of those, the method's own error
/// between the planes (the light gained where the cross-section shrinks toward a focus).
#[test]
fn thesis_floor_between_planes_gets_the_interpolated_flux() {
    let c = ctx();
    let shifts = [[0.0, 0.0], [2.5, 1.3], [5.1, 6.2], [0.7, 3.9]];
    let mean = |v: &[f32]| v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
    let mut measured = Vec::new();
    for (depth, level) in [(4.25, 1.0511), (4.75, 1.1096), (5.0, 0.9998), (5.25, 1.1578)] {
        let (mut gpu, mut cpu, mut exact) = (0.0, 0.0, 0.0);
        for &shift in &shifts {
            let scene = three_sines(depth, shift, Method::Thesis);
            let (_, e) = Underwater::new(&c, &scene).unwrap().render_parts(&c, CAUSTICS).unwrap();
            let transmitted = transmitted_flux_per_area(&scene);
            let k = shifts.len() as f64 * transmitted;
            gpu += mean(&e) / k;
            cpu += interpolated_flux_per_area(&scene, depth, false) / k;
            exact += interpolated_flux_per_area(&scene, depth, true) / k;
        }
        eprintln!(
            "thesis method, floor at {depth} m: GPU {gpu:.4}, the interpolant (CPU) {cpu:.4}, \
             the cross-section (CPU) {exact:.4} of the transmitted flux"
        );
        assert!(
            (exact - 1.0).abs() < 2e-3,
            "floor at {depth} m: the exact closed form {exact}"
        );
        assert!(
            (gpu / cpu - 1.0).abs() < 0.01,
            "floor at {depth} m: GPU {gpu} vs the interpolant {cpu}"
        );
        measured.push((depth, gpu, level));
    }
    for (depth, gpu, level) in measured {
        assert!(
            (gpu - level).abs() < 0.01,
            "floor at {depth} m: {gpu} of the transmitted flux, the thesis method's level {level}"
        );
    }
}
