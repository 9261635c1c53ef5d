//! The two OpenGL profiles (GPU against another render): every preset rendered on an OpenGL ES
//! 3.0 context (`--profile es30`) against the same preset on desktop GL 3.3+ core (`core33`),
//! both through EGL, from the same GLSL sources; and the refusals (OSMesa is desktop GL only,
//! a test that a list of presets covers every one).
//!
//! Limit: 1e-5 relative RMSE (`waterlight::output::compare`). Measured on llvmpipe (Mesa 22.3,
//! OpenGL ES 3.2 context), 64×48: 0 for every preset — the EXRs are byte-identical. llvmpipe
//! compiles both GLSL dialects to the same 32-bit float code (`precision highp` everywhere), so
//! any difference would come from the GL calls, which are the same but for the ES entry points
//! (`glClearDepthf`, `glDepthRangef`) and the read-back of R32F targets as RGBA.
mod common;

use waterlight::gl::{BackendChoice, Context, Profile};
use waterlight::output::Image;
use waterlight::pipeline::{Pipeline, RenderOptions};
use waterlight::scene::{presets, Scene};

/// The relative RMSE allowed between the profiles' images.
const LIMIT: f64 = 1e-5;

fn render(name: &str, profile: Profile) -> Image {
    let ctx = Context::new_with(BackendChoice::Egl, profile).unwrap_or_else(|e| panic!("EGL, {profile:?}: {e}"));
    assert_eq!(ctx.profile(), profile);
    let mut scene = Scene::load(name).unwrap();
    scene.set_size(64, 48).unwrap();
    let pipeline = Pipeline::new(&ctx, &scene).unwrap_or_else(|e| panic!("{name} on {profile:?}: {e}"));
    pipeline
        .render(&ctx, &RenderOptions::default())
        .unwrap_or_else(|e| panic!("{name} on {profile:?}: {e}"))
        .image
}

fn same_image_on_both_profiles(name: &str) {
    let core = render(name, Profile::Core33);
    let es = render(name, Profile::Es30);
    let d = common::assert_rel_rmse(&format!("profiles_{name}"), &es, &core, LIMIT);
    eprintln!("{name}: es30 vs core33 relative RMSE {:.3e}", d.relative_rmse);
}

macro_rules! preset_tests {
    ($($test:ident: $name:literal,)*) => {
        $(
            #[test]
            fn $test() {
                same_image_on_both_profiles($name);
            }
        )*
        /// Every preset has its test above.
        #[test]
        fn every_preset_is_compared_across_the_profiles() {
            let listed = [$($name),*];
            for p in presets::names() {
                assert!(listed.contains(&p), "preset `{p}` has no es30 vs core33 test in tests/profiles.rs");
            }
        }
    };
}

preset_tests! {
    surface_is_the_same_on_es30_and_core33: "surface",
    fig3a_is_the_same_on_es30_and_core33: "fig3a",
    fig3b_is_the_same_on_es30_and_core33: "fig3b",
    fig3c_is_the_same_on_es30_and_core33: "fig3c",
    fig8a_is_the_same_on_es30_and_core33: "fig8a",
    fig8b_is_the_same_on_es30_and_core33: "fig8b",
    fig12a_is_the_same_on_es30_and_core33: "fig12a",
    fig12b_is_the_same_on_es30_and_core33: "fig12b",
}

#[test]
fn osmesa_with_es30_is_refused_and_says_to_use_egl() {
    let err = Context::new_with(BackendChoice::Osmesa, Profile::Es30)
        .err()
        .expect("OSMesa + es30 must be refused")
        .to_string();
    assert!(
        err.contains("OSMesa makes desktop OpenGL contexts only") && err.contains("--backend egl"),
        "{err}"
    );
}

#[test]
fn the_es30_context_is_opengl_es_with_the_extensions_the_passes_need() {
    let ctx = Context::new_with(BackendChoice::Auto, Profile::Es30).unwrap();
    let i = ctx.info();
    assert!(i.version.starts_with("OpenGL ES 3."), "{}", i.version);
    assert_eq!(
        i.extensions_needed,
        [
            "GL_EXT_color_buffer_float",
            "GL_EXT_float_blend",
            "GL_OES_texture_float_linear"
        ]
    );
    let core = Context::new_with(BackendChoice::Egl, Profile::Core33).unwrap();
    assert!(!core.info().version.starts_with("OpenGL ES"), "{}", core.info().version);
    assert!(core.info().extensions_needed.is_empty());
}

#[test]
fn every_shader_gets_the_es_version_line_and_precisions_and_core33_is_unchanged() {
    let src = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    assert_eq!(Profile::Core33.adapt(src), src);
    let es = Profile::Es30.adapt(src);
    let mut lines = es.lines();
    assert_eq!(lines.next(), Some("#version 300 es"));
    assert_eq!(
        lines.next(),
        Some("precision highp float; precision highp int; precision highp sampler2D;")
    );
    assert_eq!(
        lines.collect::<Vec<_>>().join("\n") + "\n",
        src.split_once('\n').unwrap().1
    );
}

fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_waterlight"))
}

#[test]
fn info_with_es30_prints_the_es_context_and_the_extensions_the_passes_need() {
    let out = bin().args(["info", "--profile", "es30"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The value of a `key: value` line, whatever the column it is aligned to.
    let value = |key: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(key).map(str::trim))
            .unwrap_or_default()
            .to_string()
    };
    assert_eq!(value("profile:"), "es30", "{stdout}");
    assert!(value("version:").starts_with("OpenGL ES 3."), "{stdout}");
    assert!(stdout.contains("renderer:"), "{stdout}");
    for ext in [
        "GL_EXT_color_buffer_float",
        "GL_EXT_float_blend",
        "GL_OES_texture_float_linear",
    ] {
        assert!(stdout.contains(ext), "{ext}: {stdout}");
    }
    let out = bin()
        .args(["info", "--profile", "es30", "--backend", "osmesa"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("OSMesa makes desktop OpenGL contexts only"), "{stderr}");
}

#[test]
fn render_with_es30_names_the_profile_in_the_trace_and_the_stats() {
    let d = std::env::temp_dir().join(format!("waterlight-profiles-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let out = bin()
        .args(["render", "surface", "--size", "32x24", "--profile", "es30", "-o"])
        .arg(d.join("s.png"))
        .arg("--stats")
        .arg(d.join("s.json"))
        .arg("--trace-passes")
        .arg(d.join("trace.txt"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let trace = std::fs::read_to_string(d.join("trace.txt")).unwrap();
    assert!(trace.lines().next().unwrap().contains("profile es30"), "{trace}");
    let stats: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("s.json")).unwrap()).unwrap();
    assert_eq!(stats["profile"], "es30");
    assert!(stats["gl_version"].as_str().unwrap().starts_with("OpenGL ES 3."));
    let _ = std::fs::remove_dir_all(&d);
}
