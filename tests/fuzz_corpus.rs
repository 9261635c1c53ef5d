//! The regression corpus of issue 24, tier: the command line (scenes as a user gives them).
//! Each case that mutating the presets found, as a preset at 16×12 pixels and a change, with
//! the outcome it must have — a finite image, or an error whose message names the key (with a
//! memory estimate where the scene needs more than the machine). Accuracy against the reference
//! is `sea_colour_range.rs`'s; here only that a render is finite. Two groups go beyond the
//! issue's list: `ripple_time`, and the fuzz cases kept whole in `tests/fuzz/found/`. The
//! harness is `tests/fuzz/`; a failure writes the case's scene to `target/tmp/fuzz_scenes/`.
mod common;
mod fuzz;

use std::time::Duration;

use fuzz::*;
use toml::Value;

/// A case that takes longer is a hang (the reference and the scenes near the memory limit
/// take seconds).
const CASE_LIMIT: Duration = Duration::from_secs(90);

/// The child process (`tests/fuzz/mod.rs`): `corpus GROUP FROM`.
#[test]
fn worker() {
    fuzz::worker(|words| match words {
        ["corpus", group, from] => {
            let c = corpus(group);
            let n = c.len();
            (c, from.parse().unwrap(), n)
        }
        _ => panic!("expected `corpus GROUP FROM`, found {words:?}"),
    });
}

/// A preset at 16×12 with `edit` applied.
fn corpus_case(label: &str, preset: &str, edit: impl FnOnce(&mut Value), run: Run, expect: Expect) -> Case {
    let mut v = preset_value(preset);
    set(&mut v, &path_of("image.width"), Value::Integer(16));
    set(&mut v, &path_of("image.height"), Value::Integer(12));
    edit(&mut v);
    Case {
        label: format!("{preset}: {label}"),
        toml: toml::to_string(&v).unwrap(),
        run,
        expect,
    }
}

fn refused(keys: &[&str]) -> Expect {
    Expect::Refused {
        keys: keys.iter().map(|k| k.to_string()).collect(),
        estimate: false,
        forbid: Vec::new(),
        why: vec!["issue 24".into()],
    }
}

fn finite_or_refused(keys: &[&str]) -> Expect {
    Expect::FiniteOrRefused {
        keys: keys.iter().map(|k| k.to_string()).collect(),
        estimate: false,
    }
}

fn bounded_or_estimated() -> Expect {
    Expect::FiniteOrRefused {
        keys: Vec::new(),
        estimate: true,
    }
}

fn custom_water(v: &mut Value, a: Option<f64>, b: Option<f64>) {
    let mut t = vec![("type", text("custom"))];
    if let Some(a) = a {
        t.push(("a", num(a)));
    }
    if let Some(b) = b {
        t.push(("b", num(b)));
    }
    set(v, &path_of("water"), table(t));
}

fn constant_floor(v: &mut Value, depth: f64) {
    set(
        v,
        &path_of("bottom"),
        table(vec![("kind", text("constant")), ("depth", num(depth))]),
    );
}

fn corpus(group: &str) -> Vec<Case> {
    use Run::*;
    let set_at = |dotted: &'static str, x: Value| move |v: &mut Value| assert!(set(v, &path_of(dotted), x));
    match group {
        "sea_over_floor" => {
            let mut c = vec![corpus_case(
                "[bottom] kind = \"constant\" (its default depth, 5 m)",
                "fig3b",
                set_at("bottom.kind", text("constant")),
                Gpu,
                Expect::Finite,
            )];
            for (jerlov, depth) in [("3C", 5.0), ("3C", 10.0), ("5C", 5.0), ("1C", 5.0), ("3C", 20.0)] {
                c.push(corpus_case(
                    &format!("water.jerlov = \"{jerlov}\", a constant floor at {depth} m"),
                    "fig3a",
                    |v| {
                        set(v, &path_of("water.jerlov"), text(jerlov));
                        constant_floor(v, depth);
                    },
                    Gpu,
                    Expect::Finite,
                ));
            }
            c
        }
        "turbid_water" => {
            let mut c = Vec::new();
            for b in [2.0, 5.0, 10.0] {
                c.push(corpus_case(
                    &format!("custom water b = {b}"),
                    "fig3a",
                    |v| custom_water(v, None, Some(b)),
                    Gpu,
                    Expect::Finite,
                ));
            }
            for b in [30.0, 50.0, 100.0] {
                c.push(corpus_case(
                    &format!("custom water b = {b}"),
                    "fig3a",
                    |v| custom_water(v, None, Some(b)),
                    Gpu,
                    finite_or_refused(&["water.b"]),
                ));
            }
            for a in [50.0, 70.0] {
                c.push(corpus_case(
                    &format!("custom water a = {a}"),
                    "fig3a",
                    |v| custom_water(v, Some(a), None),
                    Gpu,
                    finite_or_refused(&["water.a"]),
                ));
            }
            c
        }
        "deep_planes" => vec![corpus_case(
            "sea_colour.spacing = 500",
            "fig3a",
            set_at("sea_colour.spacing", num(500.0)),
            Gpu,
            finite_or_refused(&["sea_colour.spacing"]),
        )],
        "sliver_mesh" => vec![corpus_case(
            "surface.min = [-10, 0], surface.max = [1e-9, 1e-9]",
            "fig8a",
            |v| {
                set(v, &path_of("surface.min"), arr(&[-10.0, 0.0]));
                set(v, &path_of("surface.max"), arr(&[1e-9, 1e-9]));
            },
            Gpu,
            finite_or_refused(&["surface.min", "surface.max", "surface.cells"]),
        )],
        "rounded_to_zero" => vec![
            corpus_case(
                "[underwater] spacing = 1e-300",
                "fig8b",
                set_at("underwater.spacing", num(1e-300)),
                Gpu,
                refused(&["underwater.spacing"]),
            ),
            corpus_case(
                "[surface_caustics] spacing = 1e-300",
                "fig12a",
                set_at("surface_caustics.spacing", num(1e-300)),
                Gpu,
                refused(&["surface_caustics.spacing"]),
            ),
            corpus_case(
                "[surface_caustics] reflected_spacing = 1e-300",
                "fig12a",
                set_at("surface_caustics.reflected_spacing", num(1e-300)),
                Gpu,
                refused(&["surface_caustics.reflected_spacing"]),
            ),
            corpus_case(
                "[surface_caustics] spacing = 1e-300",
                "fig12b",
                set_at("surface_caustics.spacing", num(1e-300)),
                Gpu,
                refused(&["surface_caustics.spacing"]),
            ),
            corpus_case(
                "[surface_caustics] reflected_spacing = 1e-300",
                "fig12b",
                set_at("surface_caustics.reflected_spacing", num(1e-300)),
                Gpu,
                refused(&["surface_caustics.reflected_spacing"]),
            ),
            corpus_case(
                "surface.waves[0].wavelength = 1e-300",
                "fig8a",
                |v| {
                    let p = vec![key("surface"), key("waves"), Seg::Idx(0), key("wavelength")];
                    assert!(set(v, &p, num(1e-300)));
                },
                Gpu,
                refused(&["surface.waves[0].wavelength"]),
            ),
            corpus_case(
                "animation.fps = 1e-300, frames 0..2",
                "fig8a",
                set_at("animation.fps", num(1e-300)),
                Frames(2),
                refused(&["animation.fps"]),
            ),
            corpus_case(
                "surface.max = [10, -5.9999999] (min = [-10, -6])",
                "fig8a",
                set_at("surface.max", arr(&[10.0, -5.9999999])),
                Gpu,
                refused(&["surface.max"]),
            ),
        ],
        "array_lengths" => vec![
            corpus_case(
                "surface.cells = [600, 540, \"x\", {a = 1}]",
                "surface",
                set_at(
                    "surface.cells",
                    Value::Array(vec![
                        Value::Integer(600),
                        Value::Integer(540),
                        text("x"),
                        table(vec![("a", Value::Integer(1))]),
                    ]),
                ),
                Gpu,
                refused(&["cells"]),
            ),
            corpus_case(
                "camera.position = [0, -14, 6, nan]",
                "surface",
                set_at("camera.position", arr(&[0.0, -14.0, 6.0, f64::NAN])),
                Gpu,
                refused(&["position"]),
            ),
        ],
        "reference_camera" => vec![corpus_case(
            "camera.position = [0, 0, -0.3] (render and reference)",
            "fig3c",
            |v| {
                set(v, &path_of("camera.position"), arr(&[0.0, 0.0, -0.3]));
                set(v, &path_of("image.width"), Value::Integer(8));
                set(v, &path_of("image.height"), Value::Integer(6));
            },
            GpuAndReference,
            refused(&["camera.position"]),
        )],
        "kind_message" => vec![corpus_case(
            "[bottom] kind = \"slope\" under §5",
            "fig12a",
            |v| {
                set(
                    v,
                    &path_of("bottom"),
                    table(vec![("kind", text("slope")), ("depth", num(0.4))]),
                );
            },
            Gpu,
            Expect::Refused {
                keys: vec!["bottom.kind".into()],
                estimate: false,
                forbid: vec!["\"none\"".into()],
                why: vec!["§5 takes a flat floor".into()],
            },
        )],
        "memory" => vec![
            corpus_case(
                "pipeline = \"underwater\", camera at z = -2",
                "surface",
                |v| {
                    set(v, &path_of("pipeline"), text("underwater"));
                    set(v, &path_of("camera.position"), arr(&[0.0, -14.0, -2.0]));
                },
                Gpu,
                bounded_or_estimated(),
            ),
            corpus_case(
                "surface.cells = [2048, 2048]",
                "fig8b",
                set_at(
                    "surface.cells",
                    Value::Array(vec![Value::Integer(2048), Value::Integer(2048)]),
                ),
                Gpu,
                bounded_or_estimated(),
            ),
            corpus_case(
                "surface.cells = [4096, 4096]",
                "fig12b",
                set_at(
                    "surface.cells",
                    Value::Array(vec![Value::Integer(4096), Value::Integer(4096)]),
                ),
                Gpu,
                bounded_or_estimated(),
            ),
        ],
        "ripple_time" => vec![corpus_case(
            "surface.time = 1e6 (inside the documented range; the ripples are simulated frame by frame up to it)",
            "fig12a",
            set_at("surface.time", num(1e6)),
            Gpu,
            finite_or_refused(&["surface.time"]),
        )],
        "found_by_fuzz" => found_by_fuzz(),
        _ => panic!("no corpus group `{group}`"),
    }
}

/// The scene files in `tests/fuzz/found/`: fuzz cases kept whole (each file's comment says
/// what it found); each must render finite or be refused naming a key.
fn found_by_fuzz() -> Vec<Case> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz/found");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no scene files in {}", dir.display());
    files
        .into_iter()
        .map(|p| Case {
            label: format!("tests/fuzz/found/{}", p.file_name().unwrap().to_string_lossy()),
            toml: std::fs::read_to_string(&p).unwrap(),
            run: Run::Gpu,
            expect: Expect::Either,
        })
        .collect()
}

fn check_corpus(group: &str) {
    check_corpus_within(group, CASE_LIMIT);
}

fn check_corpus_within(group: &str, limit: Duration) {
    let cases = corpus(group);
    let outcomes = run_cases(cases.len(), |from| format!("corpus {group} {from}"), limit);
    report(
        &format!("corpus {group}"),
        &format!("corpus-{group}"),
        &cases,
        &outcomes,
    );
}

/// §3 over a floor: fig3b with a constant floor, fig3a in Jerlov 3C/5C/1C over a floor at
/// 5–20 m (NaN pixels today at ≤ 10 m).
#[test]
fn corpus_sea_over_floor() {
    check_corpus("sea_over_floor");
}

/// §3 in turbid custom water: b = 2, 5, 10 m⁻¹ must render; b = 30, 50, 100 and a = 50, 70
/// render finite or are refused naming the key (accuracy is `sea_colour_reference.rs`'s).
#[test]
fn corpus_turbid_water() {
    check_corpus("turbid_water");
}

/// `sea_colour.spacing = 500`, inside the documented range.
#[test]
fn corpus_deep_planes() {
    check_corpus("deep_planes");
}

/// fig8a over a mesh 10 m by 1e-9 m.
#[test]
fn corpus_sliver_mesh() {
    check_corpus("sliver_mesh");
}

/// Values that pass the f64 check and round to 0 (or onto the other corner) as f32.
#[test]
fn corpus_rounded_to_zero() {
    check_corpus("rounded_to_zero");
}

/// Fixed-length arrays with extra elements of any type.
#[test]
fn corpus_array_lengths() {
    check_corpus("array_lengths");
}

/// `reference` makes the camera checks `render` makes.
#[test]
fn corpus_reference_camera() {
    check_corpus("reference_camera");
}

/// §5's message about floors offers only real kinds.
#[test]
fn corpus_kind_message() {
    check_corpus("kind_message");
}

/// Scenes that need gigabytes: refused up front with an estimate, or rendered within the
/// worker's 4 GiB address space and its time limit.
#[test]
fn corpus_memory() {
    check_corpus("memory");
}

/// fig12a at surface.time = 1e6 s: §5 simulates the ripples frame by frame from t = 0 (3·10⁷
/// frames at 30 fps; over a minute at 16×12 today), so it must render within the limit or be
/// refused naming the key. Found while writing `fuzz_scenes.rs`; not in the list.
#[test]
fn corpus_ripple_time() {
    check_corpus_within("ripple_time", Duration::from_secs(30));
}

/// Scenes `fuzz_scenes.rs` found beyond the list, kept as files: steep waves inside
/// the documented amplitude range giving NaN pixels (above water and in §3), and the
/// foundation view's refusal of a sloping floor naming no key.
#[test]
fn corpus_found_by_fuzz() {
    check_corpus("found_by_fuzz");
}
