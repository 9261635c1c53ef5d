//! Scene files, tier: closed forms (exact parsing). Exact test cases parse to the stated
//! values; every error names the file, the key and what was expected. The scene texts stay
//! inline: they are the inputs whose lines and columns the errors name.
use waterlight::scene::{presets, Bottom, Override, Projection, Scene, SceneError, Sky};
use waterlight::surface::HeightField;

const BASE: &str = r#"
[camera]
position = [0.0, 0.0, 10.0]
look_at = [0.0, 1.0, 0.0]
"#;

fn err(extra: &str) -> String {
    let text = format!("{BASE}\n{extra}");
    Scene::from_toml(&text, "test.toml")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_else(|| panic!("accepted:\n{text}"))
}

#[test]
fn every_preset_parses() {
    assert!(!presets::PRESETS.is_empty());
    for p in presets::PRESETS {
        let s = Scene::load(p.name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.name, p.name);
        assert!(!presets::description(p).is_empty());
    }
}

#[test]
fn exact_test_case_parses_to_stated_values() {
    let s = Scene::from_toml(
        r#"
name = "analytic"
[camera]
projection = "orthographic"
position = [0.0, 0.0, -3.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
height = 2.0
[sun]
zenith_deg = 30.0
azimuth_deg = 45.0
irradiance = 1.0
[sky]
model = "none"
[water]
type = "custom"
a = 0.1
b = 0.05
phase = "hg"
g = 0.8
index = 1.333
[surface]
kind = "waves"
[[surface.waves]]
amplitude = 0.1
wavelength = 2.0
direction_deg = 90.0
phase_deg = 180.0
[bottom]
kind = "constant"
depth = 7.5
albedo = 0.25
[spectrum]
bands = 8
"#,
        "analytic.toml",
    )
    .unwrap();
    assert_eq!(s.camera.projection, Projection::Orthographic { height: 2.0 });
    assert_eq!(s.camera.position.z, -3.0);
    assert!((s.sun.zenith - 30f32.to_radians()).abs() < 1e-6);
    assert_eq!(s.sun.irradiance, 1.0);
    assert_eq!(s.sky, Sky::None);
    assert_eq!(s.water.index, Some(1.333));
    let iop = s.water.model.iop(500.0);
    assert!((iop.a - 0.1).abs() < 1e-7 && (iop.b - 0.05).abs() < 1e-7);
    match &s.surface.field {
        HeightField::Waves(w) => {
            assert_eq!(w.len(), 1);
            assert_eq!(w[0].amplitude, 0.1);
            assert_eq!(w[0].wavelength, 2.0);
            assert!((w[0].direction - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
            assert!((w[0].phase - std::f32::consts::PI).abs() < 1e-6);
        }
        f => panic!("{f:?}"),
    }
    match &s.bottom {
        Bottom::Constant { depth, albedo, .. } => {
            assert_eq!(*depth, 7.5);
            assert_eq!(albedo.at(432.0), 0.25);
        }
        b => panic!("{b:?}"),
    }
    assert_eq!(s.bands.len(), 8);
    let flat = Scene::from_toml(BASE, "flat.toml").unwrap();
    assert!(matches!(flat.surface.field, HeightField::Flat));
    assert_eq!(flat.bottom, Bottom::Infinite);
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let e = err("[sun]\nzenith_deg = 10.0\nbrightness = 3.0\n");
    assert!(e.starts_with("test.toml: line 8, column 1"), "{e}");
    assert!(e.contains("unknown field `brightness`"), "{e}");
    assert!(e.contains("zenith_deg"), "should list the expected keys: {e}");
    assert!(!e.contains('\n'), "one line: {e}");
}

#[test]
fn out_of_range_values_name_the_key_and_the_range() {
    for (extra, key, what) in [
        ("[camera.x]\n", "camera", "unknown"),
        ("[image]\nwidth = 100000\n", "image.width", "1..=16384"),
        ("[image]\nheight = 0\n", "image.height", "1..=16384"),
        ("[sun]\nzenith_deg = 95.0\n", "sun.zenith_deg", "[0, 90]"),
        ("[water]\ntype = \"custom\"\na = -1.0\n", "water.a", "[0, 100]"),
        ("[water]\njerlov = \"IX\"\n", "water.jerlov", "Jerlov water type"),
        ("[water]\ntype = \"lake\"\n", "water.type", "\"custom\""),
        ("[water]\njerlov = \"II\"\na = 0.1\n", "water.a", "no `a`"),
        ("[surface]\nkind = \"waves\"\n", "surface.waves", "at least one"),
        (
            "[surface]\nkind = \"fft\"\n[surface.fft]\nresolution = 100\n",
            "surface.fft.resolution",
            "power of two",
        ),
        (
            "[surface]\nmin = [0.0, 0.0]\nmax = [-1.0, 5.0]\n",
            "surface.max",
            "greater than",
        ),
        (
            "[bottom]\nkind = \"constant\"\ndepth = -2.0\n",
            "bottom.depth",
            "(0, 10000)",
        ),
        (
            "[bottom]\nkind = \"constant\"\nalbedo_spectrum = [[500.0, 0.3], [450.0, 0.2]]\n",
            "bottom.albedo_spectrum[1][0]",
            "increasing",
        ),
        ("[spectrum]\nbands = 17\n", "spectrum.bands", "1..=16"),
        (
            "[[objects]]\nmodel = \"teapot\"\nalbedo_below_water = 1.5\n",
            "objects[0].albedo_below_water",
            "[0, 1]",
        ),
    ] {
        let e = err(extra);
        if what == "unknown" {
            assert!(e.contains("unknown field `x`"), "{e}");
            continue;
        }
        assert!(e.contains(&format!("key `{key}`")), "{extra}: {e}");
        assert!(e.contains(what), "{extra}: {e}");
        assert!(e.starts_with("test.toml:"), "{e}");
    }
}

#[test]
fn wrong_types_and_missing_tables() {
    let e = Scene::from_toml("[image]\nwidth = 3\n", "t.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing field `camera`"), "{e}");
    let e = err("[image]\nwidth = \"wide\"\n");
    assert!(e.contains("line 7, column 9") && e.contains("invalid type"), "{e}");
    let e = Scene::from_toml(
        "[camera]\nposition = [0.0, 0.0, 1.0]\nlook_at = [0.0, 0.0, 1.0]\n",
        "t.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("camera.look_at"), "{e}");
    let e = Scene::from_toml("this is = not toml [", "t.toml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("t.toml: line 1"), "{e}");
}

#[test]
fn unknown_preset_lists_the_presets() {
    let e = Scene::load("no-such-preset").unwrap_err().to_string();
    assert!(e.contains("no-such-preset") && e.contains("surface"), "{e}");
}

/// Values are checked as they are used, 32-bit floats: a value inside an open range in f64
/// that rounds onto its end (1e-300 → 0) is refused with the key, not a panic or a NaN later.
#[test]
fn values_that_round_out_of_range_as_f32_are_refused() {
    for (extra, key) in [
        ("[underwater]\nspacing = 1e-300\n", "underwater.spacing"),
        ("[surface_caustics]\nspacing = 1e-300\n", "surface_caustics.spacing"),
        (
            "[surface_caustics]\nreflected_spacing = 1e-300\n",
            "surface_caustics.reflected_spacing",
        ),
        ("[sea_colour]\nspacing = 1e-300\n", "sea_colour.spacing"),
        (
            "[surface]\nkind = \"waves\"\n[[surface.waves]]\namplitude = 0.1\nwavelength = 1e-300\n",
            "surface.waves[0].wavelength",
        ),
        ("[animation]\nfps = 1e-300\n", "animation.fps"),
        (
            "[surface]\nmin = [-10.0, -6.0]\nmax = [10.0, -5.9999999]\n",
            "surface.max",
        ),
        // A sliver: a cell 1e-9 m / 72 wide.
        (
            "[surface]\nmin = [-10.0, 0.0]\nmax = [1e-9, 1e-9]\ncells = [64, 72]\n",
            "surface.max",
        ),
    ] {
        let e = err(extra);
        assert!(e.contains(&format!("key `{key}`")), "{extra}: {e}");
        assert!(!e.contains("000000000000"), "numbers written short: {e}");
    }
    // Just inside: a millimetre cell and a tiny but representable spacing are accepted.
    // (An under-water scene: `[underwater]` belongs to it.)
    let ok = format!(
        "pipeline = \"underwater\"\n{BASE}\n[surface]\nmin = [0.0, 0.0]\nmax = [0.065, 0.073]\ncells = [64, 72]\n[underwater]\nspacing = 1e-30\n"
    );
    Scene::from_toml(&ok, "t.toml").unwrap();
}

/// Fixed-length arrays take exactly their length: extra elements of any type are refused with
/// the key (serde alone keeps the first elements and ignores the rest).
#[test]
fn fixed_length_arrays_take_exactly_their_length() {
    for (extra, key) in [
        ("[surface]\ncells = [600, 540, \"x\", {a = 1}]\n", "surface.cells"),
        ("[surface]\nmin = [0.0, 0.0, 1.0]\n", "surface.min"),
        ("[surface]\ncells = [600]\n", "surface.cells"),
        ("[spectrum]\nrange_nm = [400.0, 700.0, 800.0]\n", "spectrum.range_nm"),
        (
            "[[objects]]\nmodel = \"teapot\"\nposition = [0.0, 0.0, 1.0, 2.0]\n",
            "objects.position",
        ),
        (
            "[bottom]\nkind = \"constant\"\nalbedo_spectrum = [[500.0, 0.3, 9.0], [600.0, 0.2]]\n",
            "bottom.albedo_spectrum",
        ),
    ] {
        let e = err(extra);
        assert!(e.contains(&format!("key `{key}`")), "{extra}: {e}");
    }
    let e = Scene::from_toml(
        "[camera]\nposition = [0, -14, 6, nan]\nlook_at = [0.0, 1.0, 0.0]\n",
        "t.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("key `camera.position`") && e.contains("exactly 3"), "{e}");
}

/// A table or objects that only another method uses are refused, naming the table and the
/// scene's pipeline (nothing in a scene file is silently ignored).
#[test]
fn tables_of_another_pipeline_are_refused() {
    let camera = "[camera]\nposition = [0.0, -18.0, 12.0]\nlook_at = [0.0, 8.0, -4.0]\n";
    let cases = [
        (
            "pipeline = \"sea_colour\"\n",
            "[underwater]\nplanes = 4\n",
            "underwater",
            "sea_colour",
        ),
        (
            "pipeline = \"underwater\"\n",
            "[sea_colour]\nplanes = 4\n",
            "sea_colour",
            "underwater",
        ),
        ("", "[surface_caustics]\nplanes = 4\n", "surface_caustics", "surface"),
        (
            "pipeline = \"sea_colour\"\n",
            "[[objects]]\nmodel = \"teapot\"\n",
            "objects",
            "sea_colour",
        ),
    ];
    for (pipeline, table, key, kind) in cases {
        let text = format!("{pipeline}{camera}{table}");
        let e = Scene::from_toml(&text, "t.toml").expect_err(&text).to_string();
        assert!(e.contains(&format!("key `{key}`")), "{text}: {e}");
        assert!(e.contains(&format!("pipeline = \"{kind}\"")), "{text}: {e}");
    }
    // The same tables in their own method's scene load.
    for (pipeline, table) in [
        ("pipeline = \"underwater\"\n", "[underwater]\nplanes = 4\n"),
        ("pipeline = \"sea_colour\"\n", "[sea_colour]\nplanes = 4\n"),
    ] {
        let text = format!("{pipeline}{camera}{table}");
        Scene::from_toml(&text, "t.toml").unwrap_or_else(|e| panic!("{text}: {e}"));
    }
}

/// A camera under the floor is refused with the floor's depth; a scene name's control
/// characters are escaped (a name is printed in every message).
#[test]
fn camera_under_the_floor_and_control_characters_in_names() {
    let text = "pipeline = \"underwater\"\n[camera]\nposition = [0.0, 0.0, -7.0]\nlook_at = [0.0, 1.0, -7.0]\n\
                [bottom]\nkind = \"constant\"\ndepth = 5.0\n";
    let e = Scene::from_toml(text, "t.toml")
        .expect_err("camera at z = -7 under a floor 5 m deep")
        .to_string();
    assert!(e.contains("key `camera.position`") && e.contains("5 m deep"), "{e}");
    let above = text.replace("-7.0", "-4.0");
    Scene::from_toml(&above, "t.toml").unwrap_or_else(|e| panic!("camera at z = -4: {e}"));
    let named = format!("name = \"a\\u001b[31mred\\nline \\\"é\\\"\"\n{above}");
    let s = Scene::from_toml(&named, "t.toml").unwrap();
    assert_eq!(s.name, "a\\u{1b}[31mred\\nline \"é\"");
}

/// The scene files of `tests/scenes/`, by path.
fn test_scene_files() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{files:?}");
    files
}

/// A fresh folder under the system's temporary one.
fn tmp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("waterlight-scenes-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every preset and every scene file of `tests/scenes/` printed with its defaults filled in
/// loads back, from another folder, to the same scene, and prints the same text again.
#[test]
fn printed_scenes_load_back_to_the_same_scene() {
    let elsewhere = tmp_dir("printed");
    let mut names: Vec<String> = presets::names().into_iter().map(String::from).collect();
    names.extend(test_scene_files().iter().map(|p| p.display().to_string()));
    for name in &names {
        let first = Scene::load_with(name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        let text = first.to_toml().unwrap();
        let copy = elsewhere.join("printed.toml");
        std::fs::write(&copy, &text).unwrap();
        let again = Scene::load_with(&copy.display().to_string(), &[])
            .unwrap_or_else(|e| panic!("{name} printed does not load: {e}\n{text}"));
        assert!(
            again.scene == first.scene,
            "{name}: the scene printed loads to another:\n{text}"
        );
        assert_eq!(again.to_toml().unwrap(), text, "{name}: printed twice");
    }
}

/// Every default is filled in: a scene of a camera alone prints every table's values.
#[test]
fn printed_scene_fills_in_the_defaults() {
    let text = Scene::from_toml(BASE, "t.toml").map(|_| ()).and_then(|()| {
        let file = tmp_dir("defaults").join("base.toml");
        std::fs::write(&file, BASE).unwrap();
        Scene::load_with(&file.display().to_string(), &[])?.to_toml()
    });
    let printed: toml::Table = text.unwrap().parse().unwrap();
    assert_eq!(printed["pipeline"].as_str(), Some("surface"));
    assert_eq!(printed["image"]["width"].as_integer(), Some(640));
    assert_eq!(printed["camera"]["fov_deg"].as_float(), Some(45.0));
    assert_eq!(printed["sun"]["zenith_deg"].as_float(), Some(30.0));
    assert_eq!(printed["sky"]["turbidity"].as_float(), Some(2.5));
    assert_eq!(printed["surface"]["cells"].as_array().map(Vec::len), Some(2));
    assert_eq!(printed["spectrum"]["bands"].as_integer(), Some(3));
    // Only the tables of the scene's own method: the others' would be refused.
    for other in ["sea_colour", "underwater", "surface_caustics", "objects"] {
        assert!(!printed.contains_key(other), "{other} printed for a surface scene");
    }
}

/// A value that is not a short decimal, and an OBJ path relative to the scene file, print so
/// that the scene loads back the same from another folder.
#[test]
fn printed_floats_and_paths_round_trip() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/surface_caustics_plate.toml");
    let overrides = [
        Override::parse("sun.zenith_deg=33.333333333333336").unwrap(),
        Override::parse("image.exposure=0.1").unwrap(),
        Override::parse("objects.0.rotation_deg=[1e-7, 359.99999, -0.1]").unwrap(),
    ];
    let first = Scene::load_with(&src.display().to_string(), &overrides).unwrap();
    let text = first.to_toml().unwrap();
    assert!(text.contains("zenith_deg = 33.333333333333336\n"), "{text}");
    assert!(text.contains("exposure = 0.1\n"), "{text}");
    let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/plate.obj");
    assert!(
        text.contains(&format!("model = {:?}", model.display().to_string())),
        "{text}"
    );
    let copy = tmp_dir("floats").join("copy.toml");
    std::fs::write(&copy, &text).unwrap();
    let again = Scene::load_with(&copy.display().to_string(), &[]).unwrap();
    assert!(again.scene == first.scene, "{text}");
    // A height map beside its scene file.
    let dir = tmp_dir("heightmap");
    image::GrayImage::from_fn(4, 3, |x, y| image::Luma([(40 * x + 70 * y) as u8]))
        .save(dir.join("reef.png"))
        .unwrap();
    let scene = dir.join("reef.toml");
    std::fs::write(
        &scene,
        format!(
            "pipeline = \"sea_colour\"\n{BASE}[bottom]\nkind = \"heightmap\"\nfile = \"reef.png\"\n\
             min = [-20.0, -10.0]\nmax = [20.0, 30.0]\ndepth_black = 12.0\n"
        ),
    )
    .unwrap();
    let first = Scene::load_with(&scene.display().to_string(), &[]).unwrap();
    let text = first.to_toml().unwrap();
    assert!(
        text.contains(&format!("file = {:?}", dir.join("reef.png").display().to_string())),
        "{text}"
    );
    assert!(
        text.contains("depth_white = 1.0\n") && !text.contains("depth ="),
        "{text}"
    );
    std::fs::write(&copy, &text).unwrap();
    let again = Scene::load_with(&copy.display().to_string(), &[]).unwrap();
    assert!(
        matches!(again.scene.bottom, Bottom::HeightMap { .. }) && again.scene == first.scene,
        "{text}"
    );
}

/// `-D key=value` sets a key of a preset or a file before validation, replacing or adding it.
#[test]
fn overrides_set_keys_before_validation() {
    let d = |s: &str| Override::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    let s = Scene::load_with(
        "fig3a",
        &[d("sun.zenith_deg=50"), d("surface.time=2"), d("image.width=40")],
    )
    .unwrap()
    .scene;
    assert_eq!(s.sun.zenith, 50f32.to_radians());
    assert_eq!(s.surface.time, 2.0);
    assert_eq!(s.image.width, 40);
    let plain = Scene::load("fig3a").unwrap();
    assert_eq!(
        s.sun.azimuth, plain.sun.azimuth,
        "the keys not overridden are the file's"
    );
    // A table the file lacks, an array element, a bare word taken as a string.
    let s = Scene::load_with(
        "fig8a",
        &[d("objects.0.scale=2.5"), d("animation.fps=12"), d("sky.model=none")],
    )
    .unwrap()
    .scene;
    assert_eq!(s.objects[0].scale, 2.5);
    assert_eq!(s.animation.map(|a| a.fps), Some(12.0));
    assert_eq!(s.sky, Sky::None);
    // The later of two overrides of a key wins.
    let s = Scene::load_with("surface", &[d("sun.zenith_deg=10"), d("sun.zenith_deg=20")])
        .unwrap()
        .scene;
    assert_eq!(s.sun.zenith, 20f32.to_radians());
}

/// A bad overridden value gets the file's message, naming the scene, the `-D` and the key; an
/// unknown key is refused as in a file; an error of the file itself stays the file's.
#[test]
fn override_errors_name_the_override_and_the_key() {
    let err = |name: &str, ds: &[&str]| {
        let ds: Vec<Override> = ds.iter().map(|s| Override::parse(s).unwrap()).collect();
        let e = Scene::load_with(name, &ds).expect_err(&format!("{name} {ds:?}"));
        assert!(
            matches!(e, SceneError::Override(_)),
            "{name} {ds:?}: an override's error: {e:?}"
        );
        e.to_string()
    };
    let e = err("fig3a", &["sun.zenith_deg=500"]);
    assert_eq!(
        e,
        "preset `fig3a` (assets/scenes/fig3a.toml): -D sun.zenith_deg=500: key `sun.zenith_deg`: \
         expected a number in [0, 90], found 500"
    );
    let e = err("fig3a", &["sun.zenith_deg=high"]);
    assert!(
        e.contains("-D sun.zenith_deg=high: key `sun.zenith_deg`: invalid type"),
        "{e}"
    );
    let e = err("fig3a", &["sun.brightness=3"]);
    assert!(
        e.contains("-D sun.brightness=3: key `sun.brightness`: unknown field `brightness`"),
        "{e}"
    );
    let e = err("fig3a", &["lens.focus=3"]);
    assert!(
        e.contains("-D lens.focus=3") && e.contains("unknown field `lens`"),
        "{e}"
    );
    let e = err("fig8a", &["objects.3.scale=2"]);
    assert!(e.contains("-D objects.3.scale=2: `objects` has 1 element"), "{e}");
    let e = err("fig8a", &["objects.0.position=[1, 2]"]);
    assert!(
        e.contains("-D objects.0.position=[1, 2]: key `objects.position`: invalid length 2"),
        "{e}"
    );
    let e = err("fig3a", &["surface.cells.0=0"]);
    assert!(
        e.contains("-D surface.cells.0=0: key `surface.cells[0]`: expected an integer"),
        "{e}"
    );
    // A table the scene's method does not use.
    let e = err("fig3a", &["underwater.planes=4"]);
    assert!(
        e.contains("-D underwater.planes=4: key `underwater`") && e.contains("pipeline"),
        "{e}"
    );
    // An error the file and an override make together names every override.
    let e = err("fig3a", &["water.type=custom", "sun.zenith_deg=40"]);
    assert!(
        e.contains("with -D water.type=custom, -D sun.zenith_deg=40: key `water.jerlov`"),
        "{e}"
    );
    // The file's own error is the file's, with its line, whatever is overridden.
    let file = tmp_dir("own").join("bad.toml");
    std::fs::write(&file, format!("{BASE}[sun]\nzenith_deg = \"high\"\n")).unwrap();
    let path = file.display().to_string();
    let e = Scene::load_with(&path, &[Override::parse("sun.azimuth_deg=10").unwrap()])
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!("{path}: line 6, column 14: key `sun.zenith_deg`: invalid type: string \"high\", expected f64")
    );
    // …unless the override replaces it.
    Scene::load_with(&path, &[Override::parse("sun.zenith_deg=10").unwrap()]).unwrap();
}

/// A ripple surface's `time` is simulated from t = 0: past the bound that keeps it to a few
/// seconds it is refused at once, naming the key and the bound; within it, loading simulates
/// nothing.
#[test]
fn a_ripple_time_that_would_take_minutes_is_refused() {
    let text = |time: &str| {
        format!(
            "pipeline = \"surface\"\n{BASE}\n[surface]\nkind = \"ripples\"\nmin = [-50.0, -50.0]\nmax = [50.0, 50.0]\n\
             time = {time}\n[animation]\nfps = 1.0\nframes = 1000000\n"
        )
    };
    let t0 = std::time::Instant::now();
    let e = Scene::from_toml(&text("1e6"), "r.toml").unwrap_err().to_string();
    assert!(t0.elapsed().as_secs_f64() < 1.0, "refused in {:?}", t0.elapsed());
    // The default grid, 128² cells over 100 m (Δx = 0.78 m) at c = 0.3 m/s: a substep of at most
    // 0.5 Δx / (c √2) = 0.92 s (Courant 0.5), so two a frame at 1 fps, of 129² samples each.
    let per_second = 2.0 * 129.0 * 129.0;
    let bound = (waterlight::scene::MAX_RIPPLE_UPDATES / per_second).floor();
    let shown = format!("at most {bound} s");
    assert!(e.starts_with("r.toml: key `surface.time`: expected a time of"), "{e}");
    assert!(
        e.contains(&shown) && e.contains("33282 sample updates a simulated second"),
        "{e}"
    );
    assert!(e.contains("found 1000000"), "{e}");
    Scene::from_toml(&text(&format!("{}", bound - 1.0)), "r.toml").unwrap();
    Scene::from_toml(&text(&format!("{}", bound + 1.0)), "r.toml").unwrap_err();
}

/// `method = …` picks the thesis's method (default) or the corrected one; the finer switch
/// `underwater.phase_at` defaults to its method's choice, and is used as given when set against it.
#[test]
fn the_method_key_and_the_switches_that_follow_it() {
    use waterlight::scene::{Method, PhaseAt};
    let d = |s: &str| Override::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    let thesis = Scene::load("fig8a").unwrap();
    assert_eq!(thesis.method, Method::Thesis);
    assert_eq!(thesis.underwater.phase_at, PhaseAt::Vertex);
    let corrected = Scene::load_with("fig8a", &[d("method=corrected")]).unwrap().scene;
    assert_eq!(corrected.method, Method::Corrected);
    assert_eq!(corrected.underwater.phase_at, PhaseAt::Fragment);
    let mixed = Scene::load_with("fig8a", &[d("method=corrected"), d("underwater.phase_at=vertex")])
        .unwrap()
        .scene;
    assert_eq!(
        (mixed.method, mixed.underwater.phase_at),
        (Method::Corrected, PhaseAt::Vertex)
    );
    let bad = Scene::from_toml(&format!("method = \"exact\"\n{BASE}"), "test.toml")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        bad.contains("key `method`: expected one of \"thesis\", \"corrected\", found \"exact\""),
        "{bad}"
    );
    // The printed scene names its method and loads back to it.
    let text = Scene::load_with("fig8a", &[d("method=corrected")])
        .unwrap()
        .to_toml()
        .unwrap();
    assert!(text.contains("method = \"corrected\""), "{text}");
    assert_eq!(Scene::from_toml(&text, "printed.toml").unwrap(), corrected);
}
