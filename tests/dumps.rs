//! `--dump-caustics --dump-area`: the area-averaged irradiance maps (issue #18 §6), tier:
//! closed forms and exact properties — the flux through each texel over its area, on the
//! sample planes and on the floor's own plane.
use std::process::Command;

use waterlight::optics::interface::fresnel_reflectance;
use waterlight::scene::Scene;
use waterlight::underwater::Underwater;
use waterlight::water_light::BandOptics;

mod common;
use common::*;

/// `tests/scenes/underwater_flat.toml` with no absorption or scattering (a = b = 0, n = 1.34)
/// and the floor `depth` metres down (4.2 m: between the planes at 4.0 and 4.5 m).
fn flat_clear(depth: f32) -> Scene {
    scene_with(
        "underwater_flat",
        &format!(
            "[water]\ntype = \"custom\"\na = 0.0\nb = 0.0\nphase = \"isotropic\"\nindex = 1.34\n\
             [bottom]\nkind = \"constant\"\ndepth = {depth}\nalbedo = 0.5\n"
        ),
    )
}

/// The length of [a, b] ∩ [c, d].
fn overlap(a: f32, b: f32, c: f32, d: f32) -> f32 {
    (b.min(d) - a.max(c)).max(0.0)
}

/// Under a flat surface with a = b = 0 every texel of an area-averaged map is E0 cos θs T(θs)
/// times the part of it the lit region covers (the surface grid [−8, 8]² shifted by d tan θt
/// away from the sun): E0 cos θs T exactly inside, its covered fraction on the border, 0 beyond
/// — on a sample plane (2.0 m) and on the floor's plane between two (4.2 m), with a texel
/// (0.3 m) that does not divide the shift, to 1e-5 of E0 cos θs T.
#[test]
fn flat_surface_area_map_is_the_closed_form_on_every_texel() {
    let scene = flat_clear(4.2);
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let light = waterlight::scene::lighting::Lighting::new(&scene);
    let bands = BandOptics::all(&scene, &light);
    let nb = bands.len();
    let th = scene.sun.zenith;
    let texel = 0.3;
    for depth in [2.0f32, 4.2] {
        let m = p.area_irradiance(depth, texel).unwrap();
        let [w, h] = m.size;
        assert!(w * h > 1000, "{:?}", m.size);
        assert_eq!(m.texel, texel);
        assert!(
            ((m.min.x / texel).round() * texel - m.min.x).abs() < 1e-4,
            "{:?}",
            m.min
        );
        let (mut inside, mut border) = (0, 0);
        for (b, o) in bands.iter().enumerate() {
            let sin_t = th.sin() / o.n;
            let shift = -depth * sin_t / (1.0 - sin_t * sin_t).sqrt(); // toward −x: sun at azimuth 0
            let want = o.e_sun * th.cos() * (1.0 - fresnel_reflectance(th.cos(), 1.0, o.n));
            for row in 0..h {
                for col in 0..w {
                    let x0 = m.min.x + col as f32 * texel;
                    let y0 = m.min.y + (h - 1 - row) as f32 * texel;
                    let cover = overlap(x0, x0 + texel, shift - 8.0, shift + 8.0) * overlap(y0, y0 + texel, -8.0, 8.0)
                        / (texel * texel);
                    let e = m.e[(row * w + col) * nb + b];
                    assert!(
                        (e - want * cover).abs() < 1e-5 * want,
                        "{depth} m band {b} texel ({col}, {row}) at ({x0}, {y0}): {e} vs {want} × {cover}"
                    );
                    if cover > 0.999 {
                        inside += 1;
                    } else if cover > 0.001 {
                        border += 1;
                    }
                }
            }
        }
        assert!(
            inside > 3 * 2500 && border > 3 * 100,
            "{depth} m: {inside} inside, {border} on the border"
        );
    }
}

/// `tests/scenes/underwater_three_sines.toml` (three sines repeating every 8 m over a 128-cell
/// mesh, a = b = 0, one band; the floor 4.75 m down, between the planes at 4.5 and 5.0 m).
fn three_sines() -> Scene {
    scene_file("underwater_three_sines")
}

/// The area-averaged floor map of the three sines, its mean over one 8 m period (x in [−6, 2],
/// y in [−4, 4], well inside the lit region: the light drifts ~1.9 m toward −x on its way
/// down), is the flux the surface transmits per unit area, within 1% — with no translations of
/// the waves to average over: the texels integrate the caustic lines, which point samples hit
/// or miss. The floor lies between two planes, so the dump writes its own map (area_floor.exr)
/// beside the planes', and `area.json` says where each lies.
#[test]
fn three_sines_floor_area_mean_is_the_transmitted_flux() {
    let scene = three_sines();
    let c = ctx();
    let p = Underwater::new(&c, &scene).unwrap();
    let texel = 1.0 / 16.0;
    let m = p.area_irradiance(4.75, texel).unwrap();
    let [w, h] = m.size;
    let (c0, r_top) = (
        ((-6.0 - m.min.x) / texel).round() as usize,
        ((4.0 - m.min.y) / texel).round() as usize,
    );
    let n = (8.0 / texel) as usize;
    assert!(c0 + n <= w && r_top <= h && r_top >= n, "{:?} {:?}", m.min, m.size);
    // Map row 0 is the largest y: y = 4 is the top edge of row h − r_top.
    let mut sum = 0.0f64;
    for row in h - r_top..h - r_top + n {
        for col in c0..c0 + n {
            sum += m.e[row * w + col] as f64;
        }
    }
    let ratio = sum / (n * n) as f64 / transmitted_flux_per_area(&scene);
    eprintln!("three sines, floor at 4.75 m: area-averaged mean / transmitted flux {ratio:.5}");
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
    // The bright lines are kept: the map has texels far above its mean.
    let peak = m.e.iter().cloned().fold(0.0f32, f32::max) as f64;
    assert!(peak > 4.0 * sum / (n * n) as f64, "{peak}");

    // The files, through the command line: the planes', the floor's, area.json.
    let d = std::env::temp_dir().join(format!("waterlight-dump-area-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_waterlight"))
        .args(["render", "--size", "32x32", "-o"])
        .arg(d.join("img.png"))
        .arg(scene_path("underwater_three_sines"))
        .arg("--dump-caustics")
        .arg(&d)
        .args(["--dump-area", "--dump-texel", "0.0625"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let info: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("area.json")).unwrap()).unwrap();
    assert_eq!(info["texel"], 0.0625);
    assert!(info["floor_on_plane"].is_null(), "{info}");
    let maps = info["maps"].as_array().unwrap();
    assert_eq!(maps.len(), 11 + 1, "{info}");
    let floor = &maps[11];
    assert_eq!(floor["file"], "area_floor.exr");
    assert_eq!(
        (
            floor["width"].as_u64().unwrap() as usize,
            floor["height"].as_u64().unwrap() as usize
        ),
        (w, h)
    );
    let img = exr::prelude::read_all_flat_layers_from_file(d.join("area_floor.exr")).unwrap();
    let layer = &img.layer_data[0];
    let Some(exr::prelude::FlatSamples::F32(v)) = layer.channel_data.list.first().map(|c| &c.sample_data) else {
        panic!("area_floor.exr: no float channel")
    };
    assert!(v == &m.e, "area_floor.exr holds the map");
    for k in 1..=11 {
        assert!(
            d.join(format!("area_plane_{k:02}.exr")).is_file(),
            "area_plane_{k:02}.exr"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// A floor on a sample plane gets no map of its own (area.json names the plane); a texel ≤ 0,
/// or `--dump-area` without `--dump-caustics`, is a usage error (exit 2) with one line.
#[test]
fn area_dump_options_are_checked() {
    let bin = || Command::new(env!("CARGO_BIN_EXE_waterlight"));
    let d = std::env::temp_dir().join(format!("waterlight-dump-area-opts-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let flat = scene_path("underwater_flat_small");
    for (args, what) in [
        (
            vec![
                "--dump-caustics",
                d.to_str().unwrap(),
                "--dump-area",
                "--dump-texel",
                "0",
            ],
            "--dump-texel",
        ),
        (
            vec![
                "--dump-caustics",
                d.to_str().unwrap(),
                "--dump-area",
                "--dump-texel",
                "-1",
            ],
            "--dump-texel",
        ),
        (vec!["--dump-area"], "--dump-caustics"),
    ] {
        let out = bin()
            .args(["render", "-o"])
            .arg(d.join("img.png"))
            .arg(&flat)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
    }
    assert!(std::fs::read_dir(&d).unwrap().next().is_none(), "nothing written");
    // underwater_flat_small's floor (4 m) lies on plane 8: its map is that plane's.
    let out = bin()
        .args(["render", "-o"])
        .arg(d.join("img.png"))
        .arg(&flat)
        .arg("--dump-caustics")
        .arg(&d)
        .args(["--dump-area", "--dump-texel", "0.5"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let info: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("area.json")).unwrap()).unwrap();
    assert_eq!(info["floor_on_plane"], 8, "{info}");
    assert!(!d.join("area_floor.exr").exists());
    std::fs::remove_dir_all(&d).ok();
}
