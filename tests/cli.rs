//! The `waterlight` program end to end, tier: the command line. Files written whole, bad input
//! refused with one line.
use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_waterlight"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("waterlight-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn render_writes_png_exr_stats_and_trace() {
    let d = tmp("render");
    let out = bin()
        .args(["render", "-v", "surface", "--size", "96x72", "-o"])
        .arg(d.join("s.png"))
        .arg("--exr")
        .arg(d.join("s.exr"))
        .arg("--stats")
        .arg(d.join("s.json"))
        .arg("--trace-passes")
        .arg(d.join("trace.txt"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("GL: "), "GL_RENDERER logged: {stderr}");
    let png = image::open(d.join("s.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (96, 72));
    let exr = waterlight::output::read_exr(&d.join("s.exr")).unwrap();
    assert_eq!((exr.width, exr.height), (96, 72));
    assert!(exr.mean().iter().all(|&v| v > 0.1 && v.is_finite()), "{:?}", exr.mean());
    let stats: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert_eq!(stats["scene"], "surface");
    assert_eq!(stats["width"], 96);
    assert!(stats["renderer"].as_str().unwrap().len() > 3);
    assert!(stats["passes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p["name"] == "surface mesh" && p["ms"].as_f64().unwrap() > 0.0));
    let trace = std::fs::read_to_string(d.join("trace.txt")).unwrap();
    assert!(
        trace.contains("pass 1: sea beyond the mesh + sky") && trace.contains("pass 2: surface mesh"),
        "{trace}"
    );
    assert!(trace.contains("depth: test LESS, write on"), "{trace}");
    // Nothing but the requested files (no temporaries left behind).
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["s.exr", "s.json", "s.png", "trace.txt"]);
}

#[test]
fn bad_scene_gives_one_line_error_and_no_output() {
    let d = tmp("bad");
    let scene = d.join("bad.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0.0, 0.0, 5.0]\nlook_at = [0.0, 1.0, 0.0]\nfov_deg = 400.0\n",
    )
    .unwrap();
    let out = bin()
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(d.join("x.png"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].starts_with("error: ") && lines[0].contains("bad.toml") && lines[0].contains("camera.fov_deg"),
        "{err}"
    );
    assert!(!d.join("x.png").exists());
    // A preset name that does not exist lists the presets.
    let out = bin()
        .args(["render", "nope", "-o"])
        .arg(d.join("y.png"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("presets: surface"));
    // A missing output directory is refused before rendering.
    let out = bin()
        .args(["render", "surface", "-o"])
        .arg(d.join("no/such/dir/z.png"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not exist"));
    // An absurd size.
    let out = bin()
        .args(["render", "surface", "--size", "100000x10", "-o"])
        .arg(d.join("w.png"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("image.width"));
    // An image output whose extension names no format it writes; an EXR not under .png.
    let out = bin()
        .args(["render", "surface", "-o"])
        .arg(d.join("v.tif"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("give a name ending in .png (display-referred) or .exr"));
    let out = bin()
        .args(["render", "surface", "-o"])
        .arg(d.join("v.png"))
        .arg("--exr")
        .arg(d.join("v.png.tmp"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("give a name ending in .exr"));
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1, "only bad.toml remains");
}

#[test]
fn list_and_diff() {
    let out = bin().arg("list").output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("surface "));
    let d = tmp("diff");
    let mut a = waterlight::output::Image::new(4, 2);
    a.set(1, 1, [1.0, 2.0, 3.0]);
    let mut b = a.clone();
    b.set(0, 0, [0.5, 0.5, 0.5]);
    waterlight::output::write_exr(&d.join("a.exr"), &a).unwrap();
    waterlight::output::write_exr(&d.join("b.exr"), &b).unwrap();
    let out = bin()
        .arg("diff")
        .arg(d.join("a.exr"))
        .arg(d.join("a.exr"))
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("relative RMSE 0"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let out = bin()
        .arg("diff")
        .arg(d.join("a.exr"))
        .arg(d.join("b.exr"))
        .arg("--heatmap")
        .arg(d.join("h.png"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("PSNR") && !s.contains("relative RMSE 0 "), "{s}");
    assert!(d.join("h.png").exists());
    let out = bin()
        .arg("diff")
        .arg(d.join("a.exr"))
        .arg(d.join("missing.exr"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.exr"));
}

#[test]
fn info_reports_renderer() {
    for backend in ["egl", "osmesa"] {
        let out = bin().args(["info", "--backend", backend]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let s = String::from_utf8_lossy(&out.stdout);
        assert!(
            s.contains("renderer:") && s.contains("version:") && s.contains("max texture:"),
            "{s}"
        );
    }
}

/// `bench --gpu-only`: the GPU's times and passes, the thesis's time, no reference run (null in
/// the JSON, no reference line in the table).
#[test]
fn bench_gpu_only_times_without_the_reference() {
    let d = tmp("bench");
    let out = bin()
        .args(["bench", "fig12a", "--runs", "2", "--gpu-only", "--json"])
        .arg(d.join("b.json"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("GPU method: median")
            && text.contains("frames/s")
            && text.contains("profiled (each pass waited for")
            && text.contains("thesis: 0.13 s"),
        "{text}"
    );
    assert!(!text.contains("CPU reference"), "{text}");
    let rows: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("b.json")).unwrap()).unwrap();
    let row = &rows[0];
    assert_eq!(row["preset"], "fig12a");
    assert_eq!(row["runs"], 2);
    assert!(row["gpu_median_ms"].as_f64().unwrap() > 0.0);
    assert!(row["profiled_median_ms"].as_f64().unwrap() > 0.0);
    assert!(row["reference"].is_null(), "{row}");
    let passes = row["passes"].as_array().unwrap();
    // The view draws the surface mesh (its 128 × 128 cells: 32 768 triangles; the teapot is
    // under it) over the whole image, and its shading three full-screen quads (each pass only
    // where the stencil holds its kind); the CPU passes have no counts.
    let counts = |name: &str| {
        let p = passes
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("{name}: {passes:?}"));
        assert!(p["ms"].as_f64().unwrap() > 0.0, "{p}");
        let c = &p["counts"];
        (c["primitives"].as_u64().unwrap(), c["fragments"].as_u64().unwrap())
    };
    let (prims, lanes) = counts("view");
    assert!(prims >= 32_768 && lanes >= 640 * 480, "{passes:?}");
    let (prims, lanes) = counts("view: shading");
    assert!(prims == 6 && lanes >= 3 * 640 * 480, "{passes:?}");
    assert!(
        passes
            .iter()
            .any(|p| p["name"].as_str().unwrap().contains("(CPU)") && p["counts"].is_null()),
        "{passes:?}"
    );
}

/// `render fig8a --frames`: §4's waves animate (`[animation]`: the height field at t = k / fps),
/// so the frames differ; `--shard 1/2` writes only frame 1, byte for byte the frame a single
/// run writes.
#[test]
fn underwater_frames_move_and_shards_agree() {
    let d = tmp("frames");
    let run = |dir: &std::path::Path, extra: &[&str]| {
        let out = bin()
            .args(["render", "fig8a", "--size", "64x48", "--frames", "0..2"])
            .args(extra)
            .arg("-o")
            .arg(dir.join("f_{:02}.png"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    };
    let (all, shard) = (d.join("all"), d.join("shard"));
    std::fs::create_dir_all(&all).unwrap();
    std::fs::create_dir_all(&shard).unwrap();
    run(&all, &[]);
    run(&shard, &["--shard", "1/2"]);
    let read = |p: PathBuf| std::fs::read(p).unwrap();
    let (f0, f1) = (read(all.join("f_00.png")), read(all.join("f_01.png")));
    assert_ne!(f0, f1, "the waves, shafts and caustics move between frames");
    assert!(!shard.join("f_00.png").exists(), "shard 1/2 leaves frame 0 to shard 0");
    assert_eq!(read(shard.join("f_01.png")), f1, "a shard's frame is the single run's");
}

/// `--frames` on a scene without `[animation]`: one line naming the table, no file written.
#[test]
fn frames_need_an_animation() {
    let d = tmp("noanim");
    let out = bin()
        .args(["render", "fig3a", "--size", "32x24", "--frames", "0..2", "-o"])
        .arg(d.join("f_{:02}.png"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("[animation]"), "{err}");
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "no file written");
}

/// `reference` makes the same scene checks as `render` (fig3c with the camera under water, a
/// scene §3 cannot see), and a scene too large for the machine's memory is refused up front by
/// both, with the estimate and the keys that drive it — never an abort or an empty EXR.
#[test]
fn reference_and_render_refuse_what_the_pipeline_cannot_render() {
    let d = tmp("refuse");
    let fig3c = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/fig3c.toml")).unwrap();
    let under = fig3c.replace("position = [0.0, -18.0, 12.0]", "position = [0.0, 0.0, -0.3]");
    assert_ne!(under, fig3c);
    let huge = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/fig8b.toml"))
        .unwrap()
        .replace("cells = [64, 72]", "cells = [2048, 2048]");
    for (name, text, want) in [
        ("under.toml", under, "camera.position z must be > 0"),
        ("huge.toml", huge, "surface.cells × underwater.planes"),
    ] {
        let scene = d.join(name);
        std::fs::write(&scene, text).unwrap();
        for cmd in ["reference", "render"] {
            let flag = if cmd == "reference" { "--exr" } else { "-o" };
            let ext = if cmd == "reference" { "exr" } else { "png" };
            let out_path = d.join(format!("{name}.{cmd}.{ext}"));
            let out = bin()
                .arg(cmd)
                .arg(&scene)
                .args(["--size", "8x6", flag])
                .arg(&out_path)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{cmd} {name}: {err}");
            assert!(err.contains(want), "{cmd} {name}: {err}");
            assert!(!out_path.exists(), "{cmd} {name}: nothing written");
        }
    }
}

/// `reference --multiple` is checked before the reference renders: `--paths 0` and a scene that
/// is not §3 are refused at once (no panic, nothing written).
#[test]
fn reference_multiple_is_checked_before_rendering() {
    let d = tmp("multiple");
    let (exr, mc) = (d.join("r.exr"), d.join("mc.exr"));
    for (scene, paths, expect) in [("fig3a", "0", "--paths"), ("fig8a", "4", "sea_colour")] {
        let t0 = std::time::Instant::now();
        let out = bin()
            .args(["reference", scene, "--size", "16x12", "--exr"])
            .arg(&exr)
            .arg("--multiple")
            .arg(&mc)
            .args(["--paths", paths])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{scene} --paths {paths}: {err}");
        assert!(err.contains(expect) && !err.contains("panicked"), "{scene}: {err}");
        assert!(!exr.exists() && !mc.exists(), "{scene}: an output was written");
        // fig8a's reference light tracing alone takes ~20 s.
        assert!(
            t0.elapsed().as_secs_f64() < 10.0,
            "{scene}: refused only after {:?}",
            t0.elapsed()
        );
    }
}

/// Bad usage exits 2 wherever it is found, a failure of a well-formed command 1; a negative or
/// zero `--size` gets a message about the size.
#[test]
fn usage_errors_exit_2_and_failures_1() {
    let d = tmp("exit-codes");
    let png = d.join("a.png");
    let cases: [(&[&str], i32, &str); 6] = [
        (
            &["render", "fig3a", "-o", "a.tif"],
            2,
            ".png (display-referred) or .exr",
        ),
        (&["render", "fig3a", "-o", "nodir/a.png"], 2, "does not exist"),
        (&["render", "fig3a", "--size", "0x0", "-o", "PNG"], 2, "1..=16384"),
        (&["render", "fig3a", "--size", "-5x120", "-o", "PNG"], 2, "1..=16384"),
        (&["render", "fig3a", "--frames", "0..2", "-o", "PNG"], 2, "[animation]"),
        (&["render", "nosuch", "-o", "PNG"], 1, "no preset or scene file"),
    ];
    for (args, code, expect) in cases {
        let args: Vec<String> = args
            .iter()
            .map(|a| {
                if *a == "PNG" {
                    png.display().to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        let out = bin().current_dir(&d).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(!png.exists(), "{args:?} wrote {}", png.display());
    }
}

/// An error's cause is printed once: a missing file's I/O error is not repeated after the
/// message that quotes it.
#[test]
fn the_cause_is_printed_once() {
    let d = tmp("cause-once");
    let out = bin()
        .arg("diff")
        .arg(d.join("missing-a.exr"))
        .arg(d.join("missing-b.exr"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// Every output has a path of its own and the extension of what is written there, checked
/// before any work: `--stats out.png` beside `-o out.png`, `--trace-passes out.exr`, a JSON
/// written under a PNG's name are all refused, and nothing is written.
#[test]
fn outputs_are_distinct_and_of_their_kind() {
    let d = tmp("outputs");
    let p = |n: &str| d.join(n).display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "render".into(),
                "fig3a".into(),
                "-o".into(),
                p("a.png"),
                "--stats".into(),
                p("a.png"),
            ],
            "--stats",
        ),
        (
            vec![
                "reference".into(),
                "fig3a".into(),
                "--size".into(),
                "8x6".into(),
                "--exr".into(),
                p("r.exr"),
                "--multiple".into(),
                p("r.exr"),
                "--paths".into(),
                "1".into(),
            ],
            "two outputs",
        ),
        (
            vec![
                "reference".into(),
                "fig3a".into(),
                "--size".into(),
                "8x6".into(),
                "--exr".into(),
                p("s.exr"),
                "--multiple".into(),
                d.join("./x/../s.exr").display().to_string(),
                "--paths".into(),
                "1".into(),
            ],
            "two outputs",
        ),
        (
            vec![
                "render".into(),
                "fig3a".into(),
                "-o".into(),
                p("c.png"),
                "--exr".into(),
                p("c.exr"),
                "--trace-passes".into(),
                p("c.exr"),
            ],
            "--trace-passes",
        ),
        (
            vec![
                "render".into(),
                "fig3a".into(),
                "-o".into(),
                p("d.png"),
                "--stats".into(),
                p("d.txt"),
            ],
            ".json",
        ),
        (
            vec!["diff".into(), p("x.exr"), p("y.exr"), "--heatmap".into(), p("h.exr")],
            ".png",
        ),
    ];
    for (args, expect) in cases {
        let out = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    // Two distinct, well-named outputs still work.
    let out = bin()
        .args(["render", "surface", "--size", "32x24", "-o"])
        .arg(d.join("ok.png"))
        .arg("--stats")
        .arg(d.join("ok.json"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(d.join("ok.png").exists() && d.join("ok.json").exists());
}

/// Quiet by default: a render prints one summary line on stderr and nothing on stdout, a still
/// and `--frames` alike; `-v` adds the INFO lines (the GL renderer first).
#[test]
fn a_render_prints_one_summary_line_on_stderr() {
    let d = tmp("quiet");
    let still = bin()
        .args(["render", "surface", "--size", "32x24", "-o"])
        .arg(d.join("s.png"))
        .output()
        .unwrap();
    let frames = bin()
        .args(["render", "fig8a", "--size", "32x24", "--frames", "0..2", "-o"])
        .arg(d.join("f_{:02}.png"))
        .output()
        .unwrap();
    for (what, out) in [("still", &still), ("frames", &frames)] {
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{what}: {err}");
        assert!(
            out.stdout.is_empty(),
            "{what}: stdout {:?}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert_eq!(err.lines().count(), 1, "{what}: {err}");
        assert!(err.starts_with("rendered "), "{what}: {err}");
    }
    let verbose = bin()
        .args(["-v", "render", "surface", "--size", "32x24", "-o"])
        .arg(d.join("v.png"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&verbose.stderr);
    assert!(err.contains("GL: ") && err.lines().count() > 1, "{err}");
}

/// `--frames` checks every frame's outputs before the first is rendered: an EXR pattern in a
/// folder that does not exist leaves no PNG behind.
#[test]
fn frames_check_every_output_folder_first() {
    let d = tmp("frames-folders");
    let out = bin()
        .current_dir(&d)
        .args([
            "render",
            "fig8a",
            "--size",
            "16x12",
            "--frames",
            "0..2",
            "-o",
            "f_{:02}.png",
        ])
        .args(["--exr", "nosuch/f_{:02}.exr"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("nosuch"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(left.is_empty(), "left {left:?}");
}

/// `diff --threshold X` exits 1 when A's relative RMSE against B exceeds X and 0 when it does
/// not; `diff` reads PNG as well as EXR (identical files: relative RMSE 0).
#[test]
fn diff_fails_past_its_threshold_and_reads_png() {
    let d = tmp("threshold");
    for (name, size) in [("a", "32x24"), ("b", "32x24")] {
        let scene = if name == "a" { "surface" } else { "fig3a" };
        let out = bin()
            .args(["render", scene, "--size", size, "-o"])
            .arg(d.join(format!("{name}.png")))
            .arg("--exr")
            .arg(d.join(format!("{name}.exr")))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let diff = |a: &str, b: &str, t: &str| {
        bin()
            .arg("diff")
            .arg(d.join(a))
            .arg(d.join(b))
            .args(["--threshold", t])
            .output()
            .unwrap()
    };
    // Two different scenes: far apart.
    let far = diff("a.exr", "b.exr", "0.01");
    let err = String::from_utf8_lossy(&far.stderr);
    assert_eq!(far.status.code(), Some(1), "{err}");
    assert!(err.contains("exceeds --threshold"), "{err}");
    assert!(diff("a.exr", "b.exr", "1e9").status.success());
    // The same image, as PNG: within any threshold.
    let same = diff("a.png", "a.png", "0");
    assert!(same.status.success(), "{}", String::from_utf8_lossy(&same.stderr));
    assert!(
        String::from_utf8_lossy(&same.stdout).contains("relative RMSE"),
        "{same:?}"
    );
    // A negative threshold is bad usage.
    assert_eq!(diff("a.exr", "b.exr", "-1").status.code(), Some(2));
}

/// `validate --threshold X` fails (exit 1) when the GPU image is further than X from the
/// reference, and passes when within it.
#[test]
fn validate_fails_past_its_threshold() {
    let run = |t: &str| {
        bin()
            .args(["validate", "surface", "--size", "16x12", "--threshold", t])
            .output()
            .unwrap()
    };
    let strict = run("0");
    let err = String::from_utf8_lossy(&strict.stderr);
    assert_eq!(strict.status.code(), Some(1), "{err}");
    assert!(err.contains("exceeds --threshold"), "{err}");
    let loose = run("0.5");
    assert!(loose.status.success(), "{}", String::from_utf8_lossy(&loose.stderr));
}

/// `--frames` past the animation's `[animation] frames` renders them, with a warning that says
/// how long the animation is.
#[test]
fn frames_past_the_animation_warn() {
    let d = tmp("frames-past");
    let out = bin()
        .args(["render", "fig8a", "--size", "16x12", "--frames", "119..121", "-o"])
        .arg(d.join("f_{}.png"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("WARN") && err.contains("120 frames"), "{err}");
    assert!(d.join("f_119.png").exists() && d.join("f_120.png").exists());
}

/// Every option and argument of every command has help text, and `info` prints the backend as
/// `--backend` spells it.
#[test]
fn every_option_has_help_and_info_spells_the_backend_as_the_flag() {
    use clap::CommandFactory;
    let cli = waterlight::cli::Cli::command();
    let mut missing = Vec::new();
    for sub in cli.get_subcommands() {
        for arg in sub.get_arguments() {
            let id = arg.get_id().as_str();
            if id != "help" && id != "version" && arg.get_help().is_none() {
                missing.push(format!("{} {id}", sub.get_name()));
            }
        }
    }
    assert!(missing.is_empty(), "without help: {missing:?}");
    let out = bin().arg("info").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.starts_with("backend:")).unwrap_or_default();
    assert!(line.contains(" egl ") || line.contains(" osmesa "), "{line}");
}

/// The whole of a successful command's stdout as one JSON document (trailing text would fail
/// the parse).
fn json_stdout(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON document ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// `list --json`: stdout is one JSON array of every preset, {name, description, pipeline,
/// size}, the size as two numbers; the same names as `list` prints.
#[test]
fn list_json_gives_every_preset() {
    let rows = json_stdout(&bin().args(["list", "--json"]).output().unwrap());
    let rows = rows.as_array().unwrap();
    let text = bin().arg("list").output().unwrap();
    let names: Vec<&str> = std::str::from_utf8(&text.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert_eq!(
        rows.iter().map(|r| r["name"].as_str().unwrap()).collect::<Vec<_>>(),
        names
    );
    for r in rows {
        assert!(!r["description"].as_str().unwrap().is_empty(), "{r}");
        assert!(
            ["surface", "sea_colour", "underwater", "surface_caustics"].contains(&r["pipeline"].as_str().unwrap()),
            "{r}"
        );
        let size: Vec<u64> = r["size"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert!(size.len() == 2 && size.iter().all(|&n| n > 0), "{r}");
    }
    let fig3a = rows.iter().find(|r| r["name"] == "fig3a").unwrap();
    assert_eq!(
        (fig3a["pipeline"].as_str(), fig3a["size"][0].as_u64()),
        (Some("sea_colour"), Some(640))
    );
}

/// `info --json` (and `--json -`): stdout is the whole GL information as one JSON object, the
/// limits as numbers, the backend as `--backend` spells it.
#[test]
fn info_json_gives_the_whole_gl_info() {
    for flag in [&["--json"][..], &["--json", "-"]] {
        let i = json_stdout(&bin().args(["info", "--backend", "egl"]).args(flag).output().unwrap());
        assert_eq!(i["backend"], "egl", "{i}");
        assert_eq!(i["profile"], "core33", "{i}");
        assert!(i["renderer"].as_str().unwrap().len() > 3, "{i}");
        assert!(i["max_texture_size"].as_u64().unwrap() >= 2048, "{i}");
        assert!(i["max_viewport"][1].as_u64().unwrap() >= 2048, "{i}");
        assert!(i["max_draw_buffers"].as_u64().unwrap() >= 4, "{i}");
        assert!(i["khr_debug"].is_boolean() && i["extensions_needed"].is_array(), "{i}");
    }
}

/// `info`'s values start in one column, whatever the keys' and the values' widths: on es30 too,
/// whose needed extensions take a line each under their key.
#[test]
fn info_values_start_in_one_column() {
    for profile in ["core33", "es30"] {
        let out = bin()
            .args(["info", "--backend", "egl", "--profile", profile])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<Vec<char>> = text.lines().map(|l| l.chars().collect()).collect();
        assert!(lines.len() >= 12, "{text}");
        // The value's column: past the first line's key, its colon and the spaces after it.
        let first = &lines[0];
        let colon = first.iter().position(|&c| c == ':').unwrap();
        let column = colon + 1 + first[colon + 1..].iter().take_while(|&&c| c == ' ').count();
        for l in &lines {
            assert!(
                l.len() > column && l[column - 1] == ' ' && l[column] != ' ',
                "{profile}: value not at column {column}: {:?}\n{text}",
                l.iter().collect::<String>()
            );
        }
        if profile == "es30" {
            assert!(text.contains("GL_EXT_float_blend"), "{text}");
        }
    }
}

/// `render --json`: stdout is the statistics of `--stats` (numbers where numbers are due) and
/// nothing else, the summary line stays on stderr; `--json FILE` writes them to the file;
/// with `--frames`, one array, a row per frame.
#[test]
fn render_json_gives_the_stats() {
    let d = tmp("render-json");
    let out = bin()
        .args(["render", "surface", "--size", "32x24", "--json", "-o"])
        .arg(d.join("s.png"))
        .output()
        .unwrap();
    let s = json_stdout(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("rendered ") && err.lines().count() == 1, "{err}");
    assert_eq!(
        (s["scene"].as_str(), s["width"].as_u64(), s["height"].as_u64()),
        (Some("surface"), Some(32), Some(24))
    );
    for key in ["setup_ms", "render_ms", "total_ms"] {
        assert!(s[key].as_f64().unwrap() > 0.0, "{key}: {s}");
    }
    assert!(
        s["mean_rgb"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v.as_f64().unwrap() > 0.0),
        "{s}"
    );
    assert!(
        s["passes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["ms"].as_f64().unwrap() > 0.0),
        "{s}"
    );
    assert!(s.get("frame").is_none(), "a still has no frame number: {s}");
    // To a file: stdout empty, the file the same document's keys.
    let out = bin()
        .args(["render", "surface", "--size", "32x24", "-o"])
        .arg(d.join("t.png"))
        .arg("--json")
        .arg(d.join("t.json"))
        .output()
        .unwrap();
    assert!(out.status.success() && out.stdout.is_empty(), "{out:?}");
    let f: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("t.json")).unwrap()).unwrap();
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&f), keys(&s));
    // Frames: a row per frame, in order.
    let out = bin()
        .args(["render", "fig8a", "--size", "16x12", "--frames", "0..2", "--json", "-o"])
        .arg(d.join("f_{}.png"))
        .output()
        .unwrap();
    let rows = json_stdout(&out);
    let rows = rows.as_array().unwrap();
    assert_eq!(
        rows.iter().map(|r| r["frame"].as_u64().unwrap()).collect::<Vec<_>>(),
        [0, 1]
    );
    assert!(
        rows.iter()
            .all(|r| r["render_ms"].as_f64().unwrap() > 0.0 && r["width"] == 16),
        "{rows:?}"
    );
    assert!(d.join("f_0.png").exists() && d.join("f_1.png").exists());
}

/// `diff --json`: stdout is the figures as numbers, non-finite ones `null` (identical images:
/// PSNR ∞); past `--threshold` the JSON is still printed and the command exits 1; `--json FILE`
/// writes the file and prints the line as before.
#[test]
fn diff_json_gives_the_figures_as_numbers() {
    let d = tmp("diff-json");
    let mut a = waterlight::output::Image::new(4, 2);
    a.set(1, 1, [1.0, 2.0, 3.0]);
    let mut b = a.clone();
    b.set(0, 0, [0.5, 0.5, 0.5]);
    waterlight::output::write_exr(&d.join("a.exr"), &a).unwrap();
    waterlight::output::write_exr(&d.join("b.exr"), &b).unwrap();
    let diff = |x: &str, y: &str, extra: &[&str]| {
        bin()
            .arg("diff")
            .arg(d.join(x))
            .arg(d.join(y))
            .args(extra)
            .output()
            .unwrap()
    };
    let same = json_stdout(&diff("a.exr", "a.exr", &["--json"]));
    assert_eq!(same["relative_rmse"].as_f64(), Some(0.0), "{same}");
    assert!(same["psnr_db"].is_null(), "an infinite PSNR is null: {same}");
    let apart = json_stdout(&diff("a.exr", "b.exr", &["--json"]));
    assert!(apart["relative_rmse"].as_f64().unwrap() > 0.0, "{apart}");
    assert!(apart["psnr_db"].as_f64().unwrap().is_finite(), "{apart}");
    assert_eq!(apart["max_abs_error"].as_f64(), Some(0.5), "{apart}");
    assert_eq!(apart["mean_b"].as_array().unwrap().len(), 3, "{apart}");
    assert!(apart["b"].as_str().unwrap().ends_with("b.exr"), "{apart}");
    // Past the threshold: the figures on stdout, the failure on stderr, exit 1.
    let failed = diff("a.exr", "b.exr", &["--threshold", "0.01", "--json", "-"]);
    assert_eq!(failed.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&failed.stdout).unwrap();
    assert_eq!(v["relative_rmse"], apart["relative_rmse"]);
    assert!(String::from_utf8_lossy(&failed.stderr).contains("exceeds --threshold"));
    // To a file: the line on stdout as without --json.
    let out = diff("a.exr", "b.exr", &["--json", d.join("d.json").to_str().unwrap()]);
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("relative RMSE"));
    let f: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("d.json")).unwrap()).unwrap();
    assert_eq!(f["relative_rmse"], apart["relative_rmse"]);
}

/// `validate --json`: stdout is the difference's figures with the scene, size, backend and
/// times, as numbers; the summary line goes to stderr.
#[test]
fn validate_json_gives_scene_times_and_figures() {
    let out = bin()
        .args(["validate", "surface", "--size", "16x12", "--json"])
        .output()
        .unwrap();
    let v = json_stdout(&out);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("surface (thesis method): GPU "),
        "{out:?}"
    );
    assert_eq!(
        (v["scene"].as_str(), v["width"].as_u64(), v["height"].as_u64()),
        (Some("surface"), Some(16), Some(12))
    );
    assert!(v["backend"] == "egl" || v["backend"] == "osmesa", "{v}");
    for key in ["gpu_ms", "reference_ms", "relative_rmse", "max_abs_error", "psnr_db"] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}: {v}");
    }
    assert!(v["relative_rmse"].as_f64().unwrap() < 0.5, "{v}");
}

/// `bench --json`: stdout is the rows, the table goes to stderr with its pass columns aligned;
/// the error figures are numbers (§4's breakdown of a small under-water scene).
#[test]
fn bench_json_gives_the_error_figures_as_numbers() {
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/underwater_flat_small.toml");
    let out = bin()
        .arg("bench")
        .arg(&scene)
        .args(["--runs", "1", "--reference-size", "16x12", "--json"])
        .output()
        .unwrap();
    let rows = json_stdout(&out);
    let r = &rows[0]["reference"];
    assert_eq!(rows[0]["preset"], "flat");
    assert!(r["relative_rmse"].as_f64().unwrap() < 0.1, "{r}");
    let errors = r["errors"].as_array().unwrap();
    let kinds: Vec<&str> = errors.iter().map(|e| e["figure"].as_str().unwrap()).collect();
    assert_eq!(
        kinds,
        ["part", "part", "part", "caustics_box_filtered", "footprints_matched"]
    );
    for e in &errors[..4] {
        let (share, of_part) = (e["share_of_image"].as_f64().unwrap(), e["of_part"].as_f64().unwrap());
        assert!((0.0..0.1).contains(&share) && share <= of_part + 1e-12, "{e}");
    }
    assert!(errors[4]["relative_error"].as_f64().unwrap() < 0.1, "{}", errors[4]);
    assert!(errors[3]["supersample"].as_u64().unwrap() > 1);
    // The table on stderr: the figures' lines, and the pass rows' medians ending in one column.
    let table = String::from_utf8_lossy(&out.stderr);
    assert!(
        table.contains("caustics (point-sampled): ") && table.contains("GPU method: median"),
        "{table}"
    );
    let ends: Vec<usize> = table
        .lines()
        .filter(|l| l.starts_with("    ") && !l.contains('%'))
        .filter_map(|l| l.find(" ms").map(|at| l[..at].chars().count()))
        .collect();
    assert!(
        ends.len() >= 10 && ends.iter().all(|&e| e == ends[0]),
        "{ends:?}\n{table}"
    );
}

/// `--json FILE` is an output like the others: it must end in .json, differ from every other
/// output and have a folder, checked before any work; nothing is written and stdout stays empty.
#[test]
fn json_files_are_checked_like_outputs() {
    let d = tmp("json-outputs");
    let p = |n: &str| d.join(n).display().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "render".into(),
                "surface".into(),
                "-o".into(),
                p("a.png"),
                "--json".into(),
                p("a.png"),
            ],
            "--json",
        ),
        (
            vec![
                "render".into(),
                "surface".into(),
                "-o".into(),
                p("b.png"),
                "--stats".into(),
                p("b.json"),
                "--json".into(),
                p("b.json"),
            ],
            "two outputs",
        ),
        (vec!["list".into(), "--json".into(), p("l.txt")], ".json"),
        (
            vec!["info".into(), "--json".into(), p("nosuch/i.json")],
            "does not exist",
        ),
        (
            vec!["diff".into(), p("x.exr"), p("y.exr"), "--json".into(), p("x.png")],
            "--json alone",
        ),
        (
            vec!["validate".into(), "surface".into(), "--json".into(), p("v.exr")],
            "--json",
        ),
        (
            vec!["bench".into(), "fig3a".into(), "--json".into(), p("b.png")],
            "--json",
        ),
        (
            vec!["converge".into(), "fig3a".into(), "--json".into(), p("c.exr")],
            "--json",
        ),
    ];
    for (args, expect) in cases {
        let out = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(
            out.stdout.is_empty(),
            "{args:?}: {:?}",
            String::from_utf8_lossy(&out.stdout)
        );
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    // A well-named file is written, the usual text still on stdout.
    let out = bin().args(["list", "--json"]).arg(d.join("l.json")).output().unwrap();
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).starts_with("surface "));
    let rows: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("l.json")).unwrap()).unwrap();
    assert_eq!(rows[0]["name"], "surface");
}

/// The files in folder `d`, sorted.
fn files_in(d: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

/// `-D key=value` sets a scene key as the file would: the file's own value gives the same bytes,
/// another value another image, and `--print-scene` shows it without rendering anything.
#[test]
fn defines_override_scene_keys() {
    let d = tmp("defines");
    let render = |name: &str, defines: &[&str]| {
        let exr = d.join(format!("{name}.exr"));
        let mut cmd = bin();
        cmd.args(["render", "surface", "--size", "24x18", "-o"])
            .arg(d.join(format!("{name}.png")))
            .arg("--exr")
            .arg(&exr);
        for def in defines {
            cmd.args(["-D", def]);
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{defines:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read(exr).unwrap()
    };
    // The preset's own sun, 35° from the zenith.
    let plain = render("plain", &[]);
    assert_eq!(render("same", &["sun.zenith_deg=35"]), plain);
    let low = render("low", &["sun.zenith_deg=75", "sky.turbidity=6"]);
    assert_ne!(low, plain);
    let mean = |p: &str| waterlight::output::read_exr(&d.join(p)).unwrap().mean();
    assert_ne!(mean("low.exr"), mean("plain.exr"));
    // --print-scene: the scene as read, on stdout; no -o needed and nothing written.
    let quiet = tmp("defines-print");
    let out = bin()
        .current_dir(&quiet)
        .args([
            "render",
            "surface",
            "-D",
            "sun.zenith_deg=75",
            "--size",
            "24x18",
            "--print-scene",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed: toml::Table = String::from_utf8_lossy(&out.stdout).parse().unwrap();
    assert_eq!(printed["sun"]["zenith_deg"].as_float(), Some(75.0));
    assert_eq!(printed["image"]["width"].as_integer(), Some(24));
    assert!(
        printed["sun"]["azimuth_deg"].as_float().is_some(),
        "every default filled in"
    );
    assert!(files_in(&quiet).is_empty(), "{:?}", files_in(&quiet));
}

/// A bad `-D`: a value out of range or of the wrong type names the scene, the `-D` and the key
/// on one line; an unknown key is refused; one without `=` or with an empty key is bad usage.
/// All exit 2 and write nothing.
#[test]
fn bad_defines_are_refused_before_any_work() {
    let d = tmp("bad-defines");
    let png = d.join("a.png");
    let cases: [(&[&str], &str); 6] = [
        (
            &["-D", "sun.zenith_deg=500"],
            "error: preset `surface` (assets/scenes/surface.toml): -D sun.zenith_deg=500: key `sun.zenith_deg`: expected a number in [0, 90], found 500",
        ),
        (&["-D", "image.width=wide"], "-D image.width=wide: key `image.width`: invalid type"),
        (&["-D", "sun.brightness=2"], "-D sun.brightness=2: key `sun.brightness`: unknown field"),
        (&["-D", "sun"], "expected KEY=VALUE"),
        (&["-D", "=3"], "an empty key"),
        (&["-D", "sun..zenith_deg=3"], "an empty part"),
    ];
    for (define, expect) in cases {
        let out = bin()
            .args(["render", "surface", "-o"])
            .arg(&png)
            .args(define)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{define:?}: {err}");
        assert!(err.contains(expect), "{define:?}: {err}");
        assert!(files_in(&d).is_empty(), "{define:?} wrote {:?}", files_in(&d));
    }
    // bench sets the -D in each preset, all checked before any is timed.
    let out = bin()
        .args([
            "bench",
            "surface",
            "--gpu-only",
            "--runs",
            "1",
            "-D",
            "sun.zenith_deg=500",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "bench: {err}");
    assert!(
        err.contains("preset `surface`") && err.contains("-D sun.zenith_deg=500"),
        "{err}"
    );
    assert!(out.stdout.is_empty(), "nothing benchmarked");
}

/// `--print-scene` of one scene of each method, saved in another folder and rendered from a
/// third, gives the same EXR bytes as the scene itself (an OBJ path relative to the scene file
/// still resolves).
#[test]
fn printed_scenes_render_the_same_bytes() {
    let d = tmp("printed");
    let elsewhere = tmp("printed-elsewhere");
    let scenes = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    for (i, scene) in [
        "surface".to_string(),
        scenes.join("sea_colour_flat.toml").display().to_string(),
        scenes.join("underwater_flat_small.toml").display().to_string(),
        scenes.join("surface_caustics_plate.toml").display().to_string(),
    ]
    .iter()
    .enumerate()
    {
        let out = bin().args(["render", scene, "--print-scene"]).output().unwrap();
        assert!(
            out.status.success(),
            "{scene}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let printed = d.join(format!("printed_{i}.toml"));
        std::fs::write(&printed, &out.stdout).unwrap();
        let exr = |from: &str, name: &str| {
            let exr = d.join(format!("{name}_{i}.exr"));
            let out = bin()
                .current_dir(&elsewhere)
                .args(["render", from, "--size", "24x18", "-o"])
                .arg(d.join(format!("{name}_{i}.png")))
                .arg("--exr")
                .arg(&exr)
                .output()
                .unwrap();
            assert!(out.status.success(), "{from}: {}", String::from_utf8_lossy(&out.stderr));
            std::fs::read(exr).unwrap()
        };
        let original = exr(scene, "original");
        assert!(
            exr(&printed.display().to_string(), "printed") == original,
            "{scene}: the printed scene renders other bytes"
        );
    }
}

/// A ripple `surface.time` whose simulation would take minutes (here hours: fig12a's grid to
/// t = 1e6 s) is refused at once with the bound; the test fails rather than wait.
#[test]
fn a_ripple_time_of_minutes_is_refused_at_once() {
    let d = tmp("ripple-time");
    let mut child = bin()
        .args(["render", "fig12a", "--size", "16x12", "-o"])
        .arg(d.join("r.png"))
        .args([
            "-D",
            "animation.frames=1000000",
            "-D",
            "animation.fps=1",
            "-D",
            "surface.time=1e6",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed().as_secs() > 30 {
            let _ = child.kill();
            let _ = child.wait();
            panic!("still simulating after 30 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(2), "{err}");
    assert!(
        err.contains("-D surface.time=1e6: key `surface.time`: expected a time of at most"),
        "{err}"
    );
    assert!(err.contains("sample updates a simulated second"), "{err}");
    assert!(files_in(&d).is_empty());
}

/// `--method` sets the scene's method as `-D method=…` does: the trace and the JSON name it,
/// a switch set against it warns, and `reference` (which has no method) refuses it.
#[test]
fn the_method_is_chosen_named_and_checked() {
    let d = tmp("method");
    let trace = d.join("trace.txt");
    let out = bin()
        .args([
            "render",
            "fig12a",
            "--size",
            "40x30",
            "--method",
            "corrected",
            "--json",
            "-",
        ])
        .args(["-o", &d.join("a.exr").display().to_string(), "--trace-passes"])
        .arg(&trace)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(json_stdout(&out)["method"], "corrected");
    let text = std::fs::read_to_string(&trace).unwrap();
    assert!(text.lines().next().unwrap().contains("method corrected"), "{text}");
    let out = bin()
        .args(["render", "fig8a", "--print-scene", "-D", "underwater.phase_at=fragment"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("`underwater.phase_at = \"fragment\"` departs from method = \"thesis\""),
        "{err}"
    );
    let quiet = bin()
        .args([
            "render",
            "fig8a",
            "--print-scene",
            "--method",
            "corrected",
            "-D",
            "underwater.phase_at=fragment",
        ])
        .output()
        .unwrap();
    assert!(
        quiet.status.success() && quiet.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&quiet.stderr)
    );
    let out = bin()
        .args(["reference", "fig3a", "--method", "thesis", "--exr"])
        .arg(d.join("r.exr"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--method"));
    assert!(!d.join("r.exr").exists());
    let out = bin()
        .args(["render", "fig3a", "--method", "exact", "--print-scene"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
