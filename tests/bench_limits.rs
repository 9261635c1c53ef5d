//! `bench --limits` and the shares of the machine's limits in every bench row, tier: the
//! command line (and the cache of the limits through the library).
use std::path::PathBuf;
use std::process::Command;

use waterlight::gl::{BackendChoice, Context};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_waterlight"))
}

fn json_stdout(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

const LIMITS: [&str; 5] = [
    "fill_fragments_per_s",
    "triangles_per_s",
    "draw_call_us",
    "readback_bytes_per_s",
    "readback_ms_640x480",
];

fn positive_finite(v: &serde_json::Value, key: &str) -> f64 {
    let x = v[key].as_f64().unwrap_or_else(|| panic!("{key}: {v}"));
    assert!(x.is_finite() && x > 0.0, "{key} = {x}: {v}");
    x
}

/// `bench --limits --json`: one object of positive, finite rates, the renderer named, the
/// read-back of a 640 × 480 image its bytes over the measured rate; the table on stderr.
#[test]
fn limits_are_positive_finite_numbers() {
    let out = bin().args(["bench", "--limits", "--json"]).output().unwrap();
    let v = json_stdout(&out);
    for key in LIMITS {
        positive_finite(&v, key);
    }
    assert!(v["renderer"].as_str().unwrap().len() > 3, "{v}");
    let (rate, ms) = (
        positive_finite(&v, "readback_bytes_per_s"),
        positive_finite(&v, "readback_ms_640x480"),
    );
    assert!((640.0 * 480.0 * 16.0 / rate * 1e3 / ms - 1.0).abs() < 1e-9, "{v}");
    let table = String::from_utf8_lossy(&out.stderr);
    assert!(table.contains("machine limits: blended RGBA32F fill"), "{table}");
}

/// `--limits` measures the machine alone: with a preset it is a usage error (exit 2) and
/// nothing is benchmarked.
#[test]
fn limits_take_no_preset() {
    let out = bin().args(["bench", "--limits", "fig12a"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty());
}

/// A bench row carries the limits measured in the run, and each counted pass's shares are its
/// fragments (primitives) a second over the fill (triangle) limit, from the JSON's own
/// numbers; the table shows the share columns and the limits.
#[test]
fn a_pass_share_is_its_rate_over_the_limit() {
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/underwater_flat_small.toml");
    let out = bin()
        .arg("bench")
        .arg(&scene)
        .args(["--runs", "1", "--gpu-only", "--json"])
        .output()
        .unwrap();
    let rows = json_stdout(&out);
    let row = &rows[0];
    let limits = &row["limits"];
    let fill = positive_finite(limits, "fill_fragments_per_s");
    let tri = positive_finite(limits, "triangles_per_s");
    let mut counted = 0;
    for p in row["passes"].as_array().unwrap() {
        let c = &p["counts"];
        if c.is_null() {
            assert!(p["fill_share"].is_null() && p["triangle_share"].is_null(), "{p}");
            continue;
        }
        let s = p["ms"].as_f64().unwrap() / 1e3;
        let want_fill = c["fragments"].as_f64().unwrap() / s / fill;
        let want_tri = c["primitives"].as_f64().unwrap() / s / tri;
        let (got_fill, got_tri) = (p["fill_share"].as_f64().unwrap(), p["triangle_share"].as_f64().unwrap());
        assert!(
            (got_fill - want_fill).abs() <= 1e-9 * want_fill.max(1e-12),
            "{p} {limits}"
        );
        assert!((got_tri - want_tri).abs() <= 1e-9 * want_tri.max(1e-12), "{p} {limits}");
        counted += (want_fill > 0.0) as usize;
    }
    assert!(counted >= 3, "{row}");
    let table = String::from_utf8_lossy(&out.stderr);
    assert!(
        table.contains("% of fill")
            && table.contains("% of triangles")
            && table.contains("machine limits (measured in this run)"),
        "{table}"
    );
}

/// The limits are measured once a process: the second call gives the same numbers at once.
#[test]
fn limits_are_measured_once_a_process() {
    let ctx = Context::new(BackendChoice::Auto).unwrap();
    let a = waterlight::bench::machine_limits(&ctx).unwrap();
    let t0 = std::time::Instant::now();
    let b = waterlight::bench::machine_limits(&ctx).unwrap();
    assert_eq!(a, b);
    assert!(t0.elapsed().as_secs_f64() * 1e3 < a.measured_in_ms / 10.0, "{a:?}");
}
