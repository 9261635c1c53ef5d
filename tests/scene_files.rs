//! Scene files, tier: closed forms (exact parsing). Exact test cases parse to the stated
//! values; every error names the file, the key and what was expected. The scene texts stay
//! inline: they are the inputs whose lines and columns the errors name.
use waterlight::scene::{presets, Bottom, Projection, Scene, Sky};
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
