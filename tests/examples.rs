//! The examples run and write what they say: `examples/library.rs` an EXR of its scene,
//! `examples/embed/` a PNG of fig8a with the host's red quad where the host drew it. Each
//! example is built (`cargo build --example`, same profile as this test) and run as a program.
use std::path::{Path, PathBuf};
use std::process::Command;

/// Builds example `name` in this test's profile and returns its executable.
fn example(name: &str) -> PathBuf {
    // target/<profile>/deps/examples-… → target/<profile>
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().and_then(Path::parent).unwrap().to_path_buf();
    let release = profile_dir.file_name().is_some_and(|n| n == "release");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut build = Command::new(cargo);
    build
        .args(["build", "--quiet", "--example", name])
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    if release {
        build.arg("--release");
    }
    let status = build.status().expect("running cargo build");
    assert!(status.success(), "cargo build --example {name}: {status}");
    let binary = profile_dir.join("examples").join(name);
    assert!(binary.exists(), "{} missing", binary.display());
    binary
}

/// Runs example `name` with `out` as its argument; returns what it printed.
fn run(name: &str, out: &Path) -> String {
    let _ = std::fs::remove_file(out);
    let output = Command::new(example(name))
        .arg(out)
        .output()
        .expect("running the example");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "example {name}: {}\n{stdout}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains(&format!("wrote {}", out.display())), "{stdout}");
    assert!(out.exists(), "{} not written", out.display());
    stdout
}

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("examples");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_library_example_writes_its_scene_as_a_160_by_120_exr_of_the_sea() {
    let out = out_dir().join("library.exr");
    run("library", &out);
    let image = waterlight::output::read_exr(&out).unwrap();
    assert_eq!((image.width, image.height), (160, 120));
    assert_eq!(image.non_finite_pixels(), 0);
    let [r, g, b] = image.mean();
    // Open ocean under a high sun: blue above green above red, and nothing black.
    assert!(b > g && g > r && r > 0.0, "mean {r} {g} {b}");
    assert!(
        image.pixels.iter().all(|p| p.iter().sum::<f32>() > 0.0),
        "a black pixel"
    );
}

#[test]
fn the_embed_example_writes_fig8a_with_the_hosts_quad_where_the_host_drew_it() {
    let out = out_dir().join("embed.png");
    let stdout = run("embed", &out);
    // `examples/embed/main.rs`: 320 × 240, the quad at columns 208..288, rows 32..88.
    assert!(stdout.contains("columns 208..288, rows 32..88"), "{stdout}");
    let (w, h, rgb) = waterlight::output::read_png_rgb8(&out).unwrap();
    assert_eq!((w, h), (320, 240));
    let pixel = |x: usize, y: usize| &rgb[(y * w + x) * 3..(y * w + x) * 3 + 3];
    let quad = |x: usize, y: usize| (208..288).contains(&x) && (32..88).contains(&y);
    let mut water = 0;
    for y in 0..h {
        for x in 0..w {
            let p = pixel(x, y);
            if quad(x, y) {
                assert!(p[0] == 255 && p[1] == 0 && p[2] == 0, "quad pixel ({x}, {y}) is {p:?}");
            } else {
                // Under water every pixel has green or blue: a pure red one would be the
                // quad's, out of place.
                assert!(p[1] > 0 || p[2] > 0, "pixel ({x}, {y}) outside the quad is {p:?}");
                water += 1;
            }
        }
    }
    // Not black: the frame's mean is well above the darkest values.
    let mean = rgb.iter().map(|&v| f64::from(v)).sum::<f64>() / rgb.len() as f64;
    assert!(mean > 20.0, "mean 8-bit value {mean}");
    assert_eq!(water, w * h - 80 * 56);
}
