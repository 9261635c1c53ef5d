//! Issue 24's mutation test of the scene loader and the renderers, tier: the command
//! line (the scenes as a user gives them, each case in a worker process).
//!
//! A fixed seed, a few hundred mutations of the presets (`assets/scenes/*.toml`) made cheap
//! to render (16×12 pixels, coarser meshes, small shadow maps and atlases:
//! [`fuzz::mutate::cheapen`]). A mutation deletes a key, pushes a number to the ends of its
//! documented range (the checks in `src/scene/build*.rs`) and just beyond, writes 1e-300,
//! 1e30, nan or inf, swaps an enum value across pipelines, swaps a whole water, bottom or
//! surface table, moves the camera, adds or removes array elements, adds objects, animations
//! or unknown keys. Each case renders with `Pipeline::new` + `render` on one EGL context and
//! must give a finite image or an error that names a key — never a panic, an abort, a hang or
//! a NaN pixel — and a case whose mutation is invalid on its face (out of range as the f32 it
//! becomes, a wrong type, a wrong array length, an unknown key, a required key deleted) must
//! be refused. The harness is `tests/fuzz/`.
//!
//! `WATERLIGHT_FUZZ_CASES=n` runs n cases instead of the default; a failure prints each
//! failing case's number, mutations and scene, written to `target/tmp/fuzz_scenes/`.
mod common;
mod fuzz;

use std::time::{Duration, Instant};

use fuzz::mutate::fuzz_cases;
use fuzz::*;

const SEED: u64 = 0x5eed_0024_f022_5ce7;
const FUZZ_CASES: usize = 600;
/// Cases a worker runs before the parent starts a fresh one.
const CHUNK: usize = 100;
/// A case that takes longer is a hang.
const CASE_LIMIT: Duration = Duration::from_secs(30);

fn fuzz_count() -> usize {
    std::env::var("WATERLIGHT_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(FUZZ_CASES)
}

/// The child process (`tests/fuzz/mod.rs`): `fuzz FROM TO`.
#[test]
fn worker() {
    fuzz::worker(|words| match words {
        ["fuzz", from, to] => {
            let to: usize = to.parse().unwrap();
            (fuzz_cases(SEED, to), from.parse().unwrap(), to)
        }
        ["selftest", from] => {
            let c = faults();
            let n = c.len();
            (c, from.parse().unwrap(), n)
        }
        _ => panic!("expected `fuzz FROM TO` or `selftest FROM`, found {words:?}"),
    });
}

#[test]
fn fuzz_presets() {
    let n = fuzz_count();
    let cases = fuzz_cases(SEED, n);
    let t0 = Instant::now();
    let outcomes = run_cases(
        n,
        |from| format!("fuzz {from} {}", (from + CHUNK - from % CHUNK).min(n)),
        CASE_LIMIT,
    );
    eprintln!("fuzz: {n} cases in {:.1} s", t0.elapsed().as_secs_f64());
    report(&format!("fuzz (seed {SEED:#x})"), "fuzz-case", &cases, &outcomes);
}

/// Cases that fail in each way the harness must catch, and one after them that passes.
fn faults() -> Vec<Case> {
    let case = |label: &str, run: Run| Case {
        label: label.into(),
        toml: "pipeline = 1".into(),
        run,
        expect: Expect::Either,
    };
    vec![
        case("panic", Run::Fault(Fault::Panic)),
        case("abort", Run::Fault(Fault::Abort)),
        case("hang", Run::Fault(Fault::Hang)),
        case("allocation beyond the limit", Run::Fault(Fault::Alloc)),
        case("a clean refusal", Run::Gpu),
    ]
}

/// The harness itself: a panic, an abort, a hang and an allocation failure each fail their
/// case (and only it), and the cases after them still run.
#[test]
fn harness_catches_panics_aborts_hangs_and_allocation_failures() {
    let n = faults().len();
    let o = run_cases(n, |from| format!("selftest {from}"), Duration::from_secs(3));
    let texts: Vec<&str> = o.iter().map(|o| o.text.as_str()).collect();
    assert!(
        !o[0].ok && texts[0].contains("panic: a deliberate panic at"),
        "{texts:?}"
    );
    assert!(!o[1].ok && texts[1].contains("the worker died"), "{texts:?}");
    assert!(!o[2].ok && texts[2].starts_with("hang"), "{texts:?}");
    assert!(
        !o[3].ok && texts[3].contains("the worker died") && texts[3].contains("memory allocation"),
        "{texts:?}"
    );
    assert!(o[4].ok && texts[4].contains("load: refused"), "{texts:?}");
}

/// The mutations themselves: deterministic, of every kind, about half of them to be refused,
/// and each case's scene TOML that parses back (so that a failure's file reproduces it).
#[test]
fn fuzz_cases_are_deterministic_and_varied() {
    let a = fuzz_cases(SEED, FUZZ_CASES);
    let b = fuzz_cases(SEED, FUZZ_CASES);
    assert!(a.iter().zip(&b).all(|(x, y)| x.toml == y.toml && x.label == y.label));
    for c in &a {
        toml::from_str::<toml::Value>(&c.toml).unwrap_or_else(|e| panic!("{}: {e}\n{}", c.label, c.toml));
    }
    let refused = a.iter().filter(|c| matches!(c.expect, Expect::Refused { .. })).count();
    assert!(
        refused > FUZZ_CASES / 5 && refused < FUZZ_CASES * 4 / 5,
        "{refused} of {FUZZ_CASES} cases must be refused"
    );
    for word in [
        "delete",
        "pipeline = ",
        "[water]",
        "[bottom]",
        "surface.kind",
        "camera.position",
        "extra elements",
        "wrong type",
        "unknown key",
        "an object",
        "[animation]",
        "NaN",
        "inf",
        "1e-300",
    ] {
        assert!(a.iter().any(|c| c.label.contains(word)), "no mutation with `{word}`");
    }
    for preset in fuzz::mutate::FUZZ_PRESETS {
        assert!(a.iter().any(|c| c.label.starts_with(&format!("{preset}:"))));
    }
}

/// The judge's reading of messages and numbers.
#[test]
fn key_names_and_ranges_are_recognised() {
    assert!(names_a_key("key `surface.waves[0].wavelength`: expected"));
    assert!(names_a_key("camera.position z must be > 0"));
    assert!(names_a_key("objects[1].scale"));
    assert!(!names_a_key("invalid parameter wave.wavelength = 0"));
    assert!(!names_a_key("invalid mesh extent min = Vec2(-10.0, -6.0)"));
    assert!(!names_a_key("the surface. It"));
    assert!(has_estimate("needs 5.6 GiB"));
    assert!(!has_estimate("sample planes must be increasing"));
    use fuzz::mutate::valid_number;
    assert!(valid_number(0.5, 0.0, 1e3, true));
    assert!(!valid_number(1e-300, 0.0, 1e3, true));
    assert!(!valid_number(180.0 - 1e-12, 0.0, 180.0, true));
    assert!(valid_number(90.0 - 1e-12, 0.0, 90.0, false));
    assert_eq!(
        schema_names(&[key("bottom"), key("albedo_spectrum"), Seg::Idx(2), Seg::Idx(1)]),
        [
            "bottom.albedo_spectrum[][1]".to_string(),
            "bottom.albedo_spectrum[][]".to_string()
        ]
    );
}
