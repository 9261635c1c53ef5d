//! The `waterlight` program's outputs and streams, tier: the command line. `-o` writes the
//! format its extension names; a command's outputs appear together or not at all; a signal
//! removes the temporaries of unfinished writes; one progress bar, on a terminal only.
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_waterlight"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("waterlight-outputs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names in `d`, sorted, hidden temporaries included.
fn entries(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn o_writes_the_format_its_extension_names() {
    let d = tmp("format");
    // -o x.exr alone: the scene-referred EXR, byte-identical to --exr's, and no PNG.
    let out = bin()
        .args(["render", "surface", "--size", "48x36", "-o"])
        .arg(d.join("o.exr"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = bin()
        .args(["render", "surface", "--size", "48x36", "--exr"])
        .arg(d.join("e.exr"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(entries(&d), ["e.exr", "o.exr"]);
    let (o, e) = (
        std::fs::read(d.join("o.exr")).unwrap(),
        std::fs::read(d.join("e.exr")).unwrap(),
    );
    assert_eq!(o, e, "-o x.exr writes what --exr writes");
    let img = waterlight::read_exr(&d.join("o.exr")).unwrap();
    assert_eq!((img.width, img.height), (48, 36));
    assert!(
        img.mean().iter().all(|&v| v > 0.01 && v.is_finite()),
        "{:?}",
        img.mean()
    );
    // Upper-case extensions are the same formats.
    let out = bin()
        .args(["render", "surface", "--size", "48x36", "-o"])
        .arg(d.join("U.PNG"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(image::open(d.join("U.PNG")).unwrap().to_rgb8().dimensions(), (48, 36));
    // Neither -o nor --exr: a usage error naming both, nothing written.
    let out = bin().args(["render", "surface", "--size", "48x36"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--output") && stderr.contains("--exr"), "{stderr}");
    // An output that is a directory is refused before any work.
    std::fs::create_dir(d.join("dir.png")).unwrap();
    let out = bin()
        .args(["render", "surface", "--size", "48x36", "-o"])
        .arg(d.join("dir.png"))
        .arg("--exr")
        .arg(d.join("beside.exr"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a directory"));
    assert_eq!(entries(&d), ["U.PNG", "dir.png", "e.exr", "o.exr"]);
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn frames_write_the_formats_their_patterns_name() {
    let d = tmp("frames");
    let out = bin()
        .args(["render", "fig12a", "--size", "32x24", "--frames", "0..2", "-o"])
        .arg(d.join("f_{:02}.exr"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(entries(&d), ["f_00.exr", "f_01.exr"]);
    for f in ["f_00.exr", "f_01.exr"] {
        let img = waterlight::read_exr(&d.join(f)).unwrap();
        assert_eq!((img.width, img.height), (32, 24));
    }
    std::fs::remove_dir_all(d).unwrap();
}

/// A §3 reference with §3's Monte Carlo after it: the deterministic reference's EXR and PNG
/// are written to their temporaries first and wait there for the Monte Carlo. SIGTERM then
/// ends the process by the signal, removes both temporaries and leaves the old `r.exr`.
#[test]
fn a_signal_removes_the_temporaries_and_changes_no_output() {
    let d = tmp("signal");
    std::fs::write(d.join("r.exr"), b"old").unwrap();
    let mut child = bin()
        .args(["reference", "fig3a", "--size", "8x6", "--paths", "1000000", "--exr"])
        .arg(d.join("r.exr"))
        .arg("-o")
        .arg(d.join("r.png"))
        .arg("--multiple")
        .arg(d.join("m.exr"))
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    let temporaries = |d: &Path| entries(d).iter().filter(|n| n.contains(".tmp-")).count();
    while temporaries(&d) < 2 {
        assert!(
            t0.elapsed().as_secs() < 300,
            "no temporaries after 300 s: {:?}",
            entries(&d)
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the reference ended before the signal"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(
        std::fs::read(d.join("r.exr")).unwrap(),
        b"old",
        "not renamed before the Monte Carlo"
    );
    let kill = Command::new("kill")
        .arg("-TERM")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(status.signal(), Some(15), "ended by SIGTERM: {status:?}");
    assert_eq!(entries(&d), ["r.exr"], "no temporaries, no new outputs");
    assert_eq!(std::fs::read(d.join("r.exr")).unwrap(), b"old");
    std::fs::remove_dir_all(d).unwrap();
}

/// A size the scene format and GL_MAX_TEXTURE_SIZE allow (16384 per side) that the driver cannot
/// hold is refused before any work, naming the limit: llvmpipe makes no 2 GiB RGBA32F texture,
/// and a machine with less free memory than the estimate refuses it by the memory check first.
#[test]
fn a_size_the_driver_cannot_hold_is_refused_first_naming_the_limit() {
    let d = tmp("too-large");
    let t0 = std::time::Instant::now();
    let out = bin()
        .args(["render", "surface", "--size", "16384x8192", "-o"])
        .arg(d.join("big.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let probe = stderr.contains("16384x8192 RGBA32F render target (2.0 GiB")
        && stderr.contains("GL_MAX_TEXTURE_SIZE (16384) allows the size");
    let memory = stderr.contains("GiB of memory") && stderr.contains("available");
    assert!(probe || memory, "the limit named: {stderr}");
    assert!(
        !stderr.contains("incomplete: status"),
        "not the bare framebuffer status: {stderr}"
    );
    assert!(
        t0.elapsed().as_secs() < 30,
        "refused before any work: {:?}",
        t0.elapsed()
    );
    assert!(entries(&d).is_empty());
    std::fs::remove_dir_all(d).unwrap();
}

/// A reference's phases (its light tracing, then its rows) share one progress bar, redrawn in
/// place on a terminal (stderr a pseudo-terminal, through util-linux's `script`), and none is
/// drawn where stderr is not a terminal.
#[test]
fn one_progress_bar_on_a_terminal_and_none_elsewhere() {
    let d = tmp("progress");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/underwater_flat_small.toml");
    let exr = d.join("r.exr");
    let command = format!(
        "{} reference {scene} --size 16x12 --exr {}",
        env!("CARGO_BIN_EXE_waterlight"),
        exr.display()
    );
    let out = Command::new("script")
        .args(["-qec", &command, "/dev/null"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let tty = String::from_utf8_lossy(&out.stdout);
    assert!(
        tty.contains("light tracing [") && tty.contains("reference ["),
        "both phases drawn: {tty}"
    );
    assert_eq!(
        tty.matches('\n').count(),
        1,
        "one line, the summary, below one bar: {tty:?}"
    );
    assert!(tty.trim_end().ends_with(&format!("→ {}", exr.display())), "{tty:?}");
    let out = bin()
        .args(["reference", scene, "--size", "16x12", "--exr"])
        .arg(&exr)
        .output()
        .unwrap();
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains('\r') && !stderr.contains('['), "no bar: {stderr:?}");
    assert_eq!(stderr.lines().count(), 1, "{stderr:?}");
    std::fs::remove_dir_all(d).unwrap();
}

/// What a still writes beside its image (a pass trace, §3's maps, §4's caustics) is refused
/// with `--frames`, not silently left out.
#[test]
fn frames_refuse_the_outputs_of_a_still() {
    let d = tmp("frames-still");
    for extra in [
        vec!["--trace-passes".to_string(), d.join("t.txt").display().to_string()],
        vec!["--dump-caustics".to_string(), d.display().to_string()],
        vec!["--dump-maps".to_string(), d.display().to_string()],
    ] {
        let out = bin()
            .args(["render", "fig8a", "--size", "32x24", "--frames", "0..2", "-o"])
            .arg(d.join("f_{}.png"))
            .args(&extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(&format!("{} is for a still", extra[0])), "{stderr}");
    }
    assert!(entries(&d).is_empty());
    std::fs::remove_dir_all(d).unwrap();
}
