//! Waterlight as a library: a scene from a TOML string (figure 3(a)'s open ocean, small), rendered
//! on a headless context of waterlight's own and written as EXR (linear sRGB radiance).
//!
//! ```text
//! cargo run --release --example library -- target/examples/library.exr
//! ```
use std::path::PathBuf;

use waterlight::gl::{BackendChoice, Context};
use waterlight::output::write_exr;
use waterlight::pipeline::{Pipeline, RenderOptions};
use waterlight::scene::Scene;

/// §3's sea colour of clear open ocean (Jerlov IB) under a high sun behind the viewer: the
/// `fig3a` preset at 160 × 120 with a smaller surface grid (the format: README, "Scene files").
const SCENE: &str = r#"
name = "library-example"
description = "Figure 3(a)'s open ocean at 160 x 120"
pipeline = "sea_colour"

[image]
width = 160
height = 120
exposure = 0.5
tonemap = "reinhard"
white = 6.0

[camera]
projection = "perspective"
position = [0.0, -18.0, 12.0]
look_at = [0.0, 8.0, -4.0]
fov_deg = 50.0

[sun]
zenith_deg = 30.0
azimuth_deg = -120.0
irradiance = 1.8

[sky]
model = "preetham"
turbidity = 2.5

[water]
type = "jerlov"
jerlov = "IB"

[surface]
kind = "fft"
min = [-90.0, -25.0]
max = [90.0, 110.0]
cells = [96, 80]
slope_variance = 0.01
[surface.fft]
tile_size = 64.0
resolution = 64
wind_speed = 6.0
wind_direction_deg = 80.0
amplitude = 3e-6
seed = 3
small_wave_cutoff = 0.6

[bottom]
kind = "infinite"

[sea_colour]
planes = 24
spacing = 2.0
n_theta = 4
n_phi = 8
sky_theta = 3
sky_phi = 8
map_stride = 2
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/examples/library.exr"), PathBuf::from);
    let scene = Scene::from_toml(SCENE, "examples/library.rs")?;
    let ctx = Context::new(BackendChoice::Auto)?;
    let pipeline = Pipeline::new(&ctx, &scene)?;
    let rendered = pipeline.render(&ctx, &RenderOptions::default())?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    write_exr(&out, &rendered.image)?;
    let [r, g, b] = rendered.image.mean();
    println!(
        "wrote {} ({}x{} EXR, linear sRGB; mean radiance {r:.4} {g:.4} {b:.4} W m^-2 sr^-1) on {}",
        out.display(),
        rendered.image.width,
        rendered.image.height,
        ctx.info().renderer
    );
    Ok(())
}
