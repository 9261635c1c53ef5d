//! A host program with a GL context of its own has waterlight render figure 8(a) into its own
//! texture, draws a quad of its own over it, reads the texture back and writes a PNG.
//!
//! ```text
//! cargo run --release --example embed -- target/examples/embed.png
//! ```
//!
//! The host (`host.rs`) makes an EGL context with no window system and a framebuffer with an
//! RGBA32F texture. Waterlight adopts the context through the host's loader
//! (`Context::from_loader`), builds the §4 pipeline and draws into the host's texture through
//! the `IntoHost` sink (each band group added in linear sRGB). Every pipeline call leaves the
//! state `waterlight::gl::guest` describes: the host's framebuffers bound again, the rest at GL's
//! initial values; the host then draws its quad setting only its own framebuffer, viewport,
//! program and vertex array.
mod host;

use std::path::PathBuf;

use waterlight::gl::{Context, HostTarget};
use waterlight::kit::{IntoHost, Timer};
use waterlight::output::{write_png, Display, Image};
use waterlight::pipeline::{Pipeline, RenderOptions};
use waterlight::scene::Scene;

/// The image size, pixels.
const WIDTH: usize = 320;
const HEIGHT: usize = 240;
/// The host's quad, `[x, y, width, height]` in GL pixels from the lower left: in the PNG (row
/// 0 at the top) columns 208..288, rows 32..88 (`tests/examples.rs` looks for it there).
const QUAD: [i32; 4] = [208, 152, 80, 56];
/// Its colour, linear: a pure red no water scene has, bright enough to show as (255, 0, 0).
const QUAD_COLOUR: [f32; 4] = [100.0, 0.0, 0.0, 1.0];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/examples/embed.png"), PathBuf::from);
    let debug = std::env::var_os("WATERLIGHT_GL_DEBUG").is_some();
    let host = host::HostGl::new(debug)?;
    let frame = host.rgba32f_framebuffer(WIDTH, HEIGHT)?;

    // SAFETY: `host`'s context is current on this thread and stays so (it is dropped last);
    // its loader returns that context's entry points.
    let ctx = unsafe { Context::from_loader(|name| host.get_proc_address(name)) }?;
    let mut scene = Scene::load("fig8a")?;
    scene.set_size(WIDTH, HEIGHT)?;
    let pipeline = Pipeline::new(&ctx, &scene)?;
    let target = HostTarget::texture(&ctx, frame.texture.0.get(), WIDTH, HEIGHT)?;
    let mut sink = IntoHost::new(&ctx, target, &scene.bands)?;
    pipeline.draw(&ctx, &RenderOptions::default(), &mut Timer::new(&ctx), &mut sink)?;

    host.draw_quad(&frame, QUAD, QUAD_COLOUR)?;
    let rgba = host.read_rgba(&frame)?;
    let image = Image::from_rgba_f32_bottom_up(WIDTH, HEIGHT, &rgba);
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let display = Display {
        exposure: scene.image.exposure,
        tonemap: scene.image.tonemap,
        white: scene.image.white,
    };
    write_png(&out, &image, &display)?;
    let [x, y, w, h] = QUAD.map(|v| v as usize);
    println!(
        "wrote {} ({WIDTH}x{HEIGHT} PNG): fig8a rendered by waterlight ({}) into the host's RGBA32F \
         texture on {}, and the host's red quad over it at columns {x}..{}, rows {}..{} (row 0 at the top)",
        out.display(),
        ctx.info().renderer,
        host.platform,
        x + w,
        HEIGHT - y - h,
        HEIGHT - y
    );
    Ok(())
}
