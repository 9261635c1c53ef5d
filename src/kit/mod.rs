//! What every section's pipeline uses, below them all: per-pass timing, the rendered image,
//! the band groups (four wavelengths per RGBA32F target) and their assembly into an image,
//! the uniforms shared by many programs (camera, light at the surface, the sky texture),
//! triangle meshes as GL geometry, and the sinks a frame goes to (the library's read-back, or
//! the host's texture or framebuffer: [`present`]). Nothing here imports a section.
use std::time::Instant;

use serde::Serialize;

use crate::gl::{Context, GlError, PipelineCounts};
use crate::output::Image;

mod bands;
mod light;
mod mesh;
pub mod present;
pub mod progress;
mod scattering;
mod section;

pub use bands::{assemble, band_groups, pack, spectral_to_image};
pub use light::{sky_texture, Camera, SurfaceLight, SurfaceLightUniforms, SKY_TEXTURE};
pub(crate) use mesh::{mesh_arrays_geometry, mesh_geometry};
pub use present::IntoHost;
pub use scattering::Scattering;
pub use section::{Discard, GroupSink, ReadBack, RenderOptions, Section};

/// Wall time of one pass (GL work included: the timer waits with glFinish), and what the GL
/// pipeline did in it (none for CPU work, or where the driver has no pipeline statistics).
#[derive(Clone, Debug, Serialize)]
pub struct PassTime {
    /// The pass's name (repeated passes of one name are summed).
    pub name: String,
    /// Wall time, milliseconds.
    pub ms: f64,
    /// Vertices, primitives and fragments the GL pipeline processed, where the driver counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub counts: Option<PipelineCounts>,
}

/// Per-pass times of a frame while the context profiles ([`Context::set_profiling`]); while it
/// does not, the timer records nothing and adds no wait.
pub struct Timer {
    /// The passes timed so far, in order of their first run.
    pub passes: Vec<PassTime>,
    profiling: bool,
}

impl Timer {
    /// A timer that records while `ctx` profiles.
    pub fn new(ctx: &Context) -> Timer {
        Timer {
            passes: Vec::new(),
            profiling: ctx.profiling(),
        }
    }

    /// Runs `f`; when profiling, waits for the GL work it issued and records its time and
    /// pipeline counts under `name` (summing repeated names).
    pub fn time<T>(&mut self, ctx: &Context, name: &str, f: impl FnOnce() -> Result<T, GlError>) -> Result<T, GlError> {
        if !self.profiling {
            return f();
        }
        let t0 = Instant::now();
        let (r, counts) = ctx.pipeline_counts(f)?;
        ctx.finish();
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        match self.passes.iter_mut().find(|p| p.name == name) {
            Some(p) => {
                p.ms += ms;
                p.counts = match (p.counts, counts) {
                    (Some(a), Some(b)) => Some(a + b),
                    (a, b) => a.or(b),
                };
            }
            None => self.passes.push(PassTime {
                name: name.to_string(),
                ms,
                counts,
            }),
        }
        Ok(r)
    }

    /// Records CPU work timed by the caller (from `since`; no pipeline counts) when profiling.
    pub fn cpu(&mut self, name: &str, since: Instant) {
        if self.profiling {
            self.passes.push(PassTime {
                name: name.to_string(),
                ms: since.elapsed().as_secs_f64() * 1e3,
                counts: None,
            });
        }
    }

    /// Runs the CPU work `cpu` and the GL work `gl` (which may time its passes): while
    /// profiling one after the other, `cpu` timed under `name`; otherwise `cpu` on a second
    /// thread while this one issues `gl` (llvmpipe's rasteriser threads leave a core idle for
    /// part of every pass). `cpu` must not depend on `gl`: the results are the same either way.
    pub fn beside<A: Send, B>(
        &mut self,
        name: &str,
        cpu: impl FnOnce() -> A + Send,
        gl: impl FnOnce(&mut Timer) -> B,
    ) -> (A, B) {
        if self.profiling {
            let t0 = Instant::now();
            let a = cpu();
            self.cpu(name, t0);
            return (a, gl(self));
        }
        std::thread::scope(|s| {
            let h = s.spawn(cpu);
            let b = gl(self);
            (h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)), b)
        })
    }
}

/// A rendered image.
pub struct Rendered {
    /// Linear sRGB radiance (W m⁻² sr⁻¹, luminous-weighted: Y = ∫ L ȳ dλ), row 0 at the top.
    pub image: Image,
    /// Spectral radiance per band, W m⁻² sr⁻¹ nm⁻¹, row 0 at the top, `bands.len()` values a
    /// pixel.
    pub spectral: Vec<f32>,
    /// Per-pass times while the context profiles ([`Context::set_profiling`]), else empty.
    pub timings: Vec<PassTime>,
}

/// Refuses an image with any NaN or infinite pixel ([`crate::Error::NonFinite`]).
pub(crate) fn check_finite(what: &'static str, scene: &str, image: &Image) -> Result<(), crate::Error> {
    match image.non_finite_pixels() {
        0 => Ok(()),
        count => Err(crate::Error::NonFinite {
            what,
            scene: scene.to_string(),
            count,
            total: image.pixels.len(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_image_with_a_nan_or_an_infinity_is_refused_with_the_count() {
        let mut im = Image::new(4, 3);
        check_finite("the GPU image", "s", &im).unwrap();
        im.set(1, 1, [0.0, f32::NAN, 0.0]);
        im.set(2, 0, [f32::INFINITY, 0.0, 0.0]);
        im.set(3, 2, [0.0, 0.0, f32::NEG_INFINITY]);
        let e = check_finite("the GPU image", "s", &im).unwrap_err();
        assert!(
            matches!(
                e,
                crate::Error::NonFinite {
                    count: 3,
                    total: 12,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("3 of 12 pixels"), "{e}");
    }
}
