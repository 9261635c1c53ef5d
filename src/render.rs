//! What every pipeline returns: the image, its spectral bands and per-pass timings; plus the
//! band-group layout shared by the pipelines (four wavelength bands per RGBA32F target).
use std::time::Instant;

use serde::Serialize;

use crate::gl::{Context, GlError, PipelineCounts, Uniform};
use crate::optics::spectrum::{Bands, SpectralToRgb};
use crate::output::Image;

/// Wall time of one pass (GL work included: the timer waits with glFinish), and what the GL
/// pipeline did in it (none for CPU work, or where the driver has no pipeline statistics).
#[derive(Clone, Debug, Serialize)]
pub struct PassTime {
    pub name: String,
    pub ms: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub counts: Option<PipelineCounts>,
}

/// Per-pass times of a frame while the context profiles ([`Context::set_profiling`]); while it
/// does not, the timer records nothing and adds no wait.
pub struct Timer {
    pub passes: Vec<PassTime>,
    profiling: bool,
}

impl Timer {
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
    /// Linear sRGB radiance (see the README's units), row 0 at the top.
    pub image: Image,
    /// Spectral radiance per band, row 0 at the top, `bands.len()` values a pixel.
    pub spectral: Vec<f32>,
    pub timings: Vec<PassTime>,
}

/// Wavelengths in groups of four (one per RGBA channel); the last group is padded by
/// repeating its last wavelength (padded channels are ignored).
pub fn band_groups(bands: &Bands) -> Vec<[f32; 4]> {
    bands
        .centres
        .chunks(4)
        .map(|c| {
            let mut g = [c[c.len() - 1]; 4];
            g[..c.len()].copy_from_slice(c);
            g
        })
        .collect()
}

/// Combines per-group RGBA read-backs (row 0 at the bottom) into spectral values and a
/// linear sRGB image (row 0 at the top); rows on the machine's cores (~7 ms of a 640×480
/// frame on one).
pub fn assemble(width: usize, height: usize, bands: &Bands, groups: &[Vec<f32>]) -> (Image, Vec<f32>) {
    let nb = bands.len();
    let conv = SpectralToRgb::new(bands);
    let parts = crate::parallel::map_ranges(height, 64, |rows| {
        let mut spectral = vec![0f32; rows.len() * width * nb];
        let mut pixels = Vec::with_capacity(rows.len() * width);
        for (k, y) in rows.enumerate() {
            let gl_row = height - 1 - y;
            for x in 0..width {
                let vals = &mut spectral[(k * width + x) * nb..(k * width + x + 1) * nb];
                for (b, v) in vals.iter_mut().enumerate() {
                    *v = groups[b / 4][(gl_row * width + x) * 4 + b % 4];
                }
                pixels.push(conv.to_linear_srgb(vals));
            }
        }
        (spectral, pixels)
    });
    let mut spectral = Vec::with_capacity(width * height * nb);
    let mut pixels = Vec::with_capacity(width * height);
    for (s, p) in parts {
        spectral.extend_from_slice(&s);
        pixels.extend_from_slice(&p);
    }
    (Image { width, height, pixels }, spectral)
}

/// Converts spectral values (row 0 at the top) to a linear sRGB image.
pub fn spectral_to_image(width: usize, height: usize, bands: &Bands, spectral: &[f32]) -> Image {
    let nb = bands.len();
    let conv = SpectralToRgb::new(bands);
    let mut image = Image::new(width, height);
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            image.set(x, y, conv.to_linear_srgb(&spectral[i * nb..(i + 1) * nb]));
        }
    }
    image
}

/// What `render` can ask of a pipeline beyond the scene.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// §3: which scattering orders the image contains.
    pub scattering: crate::sea_colour::Scattering,
    /// §3: write every map as EXR into this folder.
    pub dump_maps: Option<std::path::PathBuf>,
}

/// The pipeline a scene asks for, built once and rendered any number of times.
pub enum Pipeline {
    Surface(Box<crate::above_water::AboveWater>),
    SeaColour(Box<crate::sea_colour::SeaColour>),
    Underwater(Box<crate::underwater::Underwater>),
    SurfaceCaustics(Box<crate::surface_caustics::SurfaceCaustics>),
}

impl Pipeline {
    pub fn new(ctx: &Context, scene: &crate::scene::Scene) -> Result<Pipeline, crate::Error> {
        use crate::scene::PipelineKind;
        Self::check(scene)?;
        Ok(match scene.pipeline {
            PipelineKind::Surface => Pipeline::Surface(Box::new(crate::above_water::AboveWater::new(ctx, scene)?)),
            PipelineKind::SeaColour => Pipeline::SeaColour(Box::new(crate::sea_colour::SeaColour::new(ctx, scene)?)),
            PipelineKind::Underwater => Pipeline::Underwater(Box::new(crate::underwater::Underwater::new(ctx, scene)?)),
            PipelineKind::SurfaceCaustics => {
                let mut scene = scene.clone();
                crate::surface_caustics::animate::at_time(&mut scene)?;
                Pipeline::SurfaceCaustics(Box::new(crate::surface_caustics::SurfaceCaustics::new(ctx, &scene)?))
            }
        })
    }

    /// Whether the scene's pipeline can render it (camera side, bottom, grid, sizes) within the
    /// machine's memory ([`crate::memory`]), checked
    /// before any GL or CPU work: the GPU pipelines and the references both start with it.
    pub fn check(scene: &crate::scene::Scene) -> Result<(), crate::Error> {
        use crate::scene::PipelineKind;
        match scene.pipeline {
            PipelineKind::Surface => crate::above_water::check_scene(scene),
            PipelineKind::SeaColour => crate::sea_colour::check_scene(scene),
            PipelineKind::Underwater => crate::underwater::check_scene(scene),
            PipelineKind::SurfaceCaustics => crate::surface_caustics::check_scene(scene),
        }?;
        crate::memory::Estimate::of(scene).check(scene, crate::memory::available())
    }

    /// Renders one image; an image with any NaN or infinite pixel is an error, never returned.
    pub fn render(&self, ctx: &Context, opts: &RenderOptions) -> Result<Rendered, crate::Error> {
        let (r, scene) = match self {
            Pipeline::Surface(p) => (p.render(ctx)?, &p.scene().name),
            Pipeline::SeaColour(p) => (
                p.render(ctx, opts.scattering, opts.dump_maps.as_deref())?,
                &p.scene().name,
            ),
            Pipeline::Underwater(p) => (p.render(ctx)?, &p.scene().name),
            Pipeline::SurfaceCaustics(p) => (p.render(ctx)?, &p.scene().name),
        };
        check_finite("the GPU image", scene, &r.image)?;
        Ok(r)
    }

    /// CPU time spent on precomputed tables at creation, ms (0 when there are none).
    pub fn precompute_ms(&self) -> f64 {
        match self {
            Pipeline::Surface(_) | Pipeline::Underwater(_) | Pipeline::SurfaceCaustics(_) => 0.0,
            Pipeline::SeaColour(p) => p.precompute_ms,
        }
    }
}

/// Refuses an image with any NaN or infinite pixel ([`crate::Error::NonFinite`]).
pub fn check_finite(what: &'static str, scene: &str, image: &Image) -> Result<(), crate::Error> {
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

/// The uniforms of `glsl/common/camera.glsl`, declared once for every program that uses it.
pub const CAMERA_UNIFORMS: [(&str, crate::gl::UniformKind); 7] = {
    use crate::gl::UniformKind::*;
    [
        ("viewport", Vec2),
        ("cam_pos", Vec3),
        ("cam_forward", Vec3),
        ("cam_right", Vec3),
        ("cam_up", Vec3),
        ("cam_half", Vec2),
        ("cam_ortho", Int),
    ]
};

/// Values for [`CAMERA_UNIFORMS`]: the camera frame and the target size in pixels.
pub fn camera_uniforms(
    f: &crate::scene::camera::CameraFrame,
    w: usize,
    h: usize,
) -> [(&'static str, Uniform<'static>); 7] {
    [
        ("viewport", Uniform::Vec2([w as f32, h as f32])),
        ("cam_pos", Uniform::Vec3(f.position.to_array())),
        ("cam_forward", Uniform::Vec3(f.forward.to_array())),
        ("cam_right", Uniform::Vec3(f.right.to_array())),
        ("cam_up", Uniform::Vec3(f.up.to_array())),
        ("cam_half", Uniform::Vec2(f.half)),
        ("cam_ortho", Uniform::Int(f.orthographic as i32)),
    ]
}

/// The uniforms of `glsl/common/surface_light.glsl`.
pub const SURFACE_LIGHT_UNIFORMS: [(&str, crate::gl::UniformKind); 7] = {
    use crate::gl::UniformKind::*;
    [
        ("n_water", Vec4),
        ("sun_dir", Vec3),
        ("sun_radiance", Vec4),
        ("sun_cos_radius", Float),
        ("sun_irradiance", Vec4),
        ("slope_variance", Float),
        ("sky", Sampler2d),
    ]
};

/// The light at the surface for one band group, as [`SURFACE_LIGHT_UNIFORMS`] takes it.
pub struct SurfaceLight<'a> {
    /// Refractive index per band.
    pub n: [f32; 4],
    /// Radiance inside the sun's disc per band.
    pub sun_radiance: [f32; 4],
    /// Solar irradiance per band.
    pub sun_irradiance: [f32; 4],
    /// The lat-long sky texture of the group.
    pub sky: &'a crate::gl::Texture2d,
}

impl<'a> SurfaceLight<'a> {
    pub fn uniforms(
        &self,
        light: &crate::scene::lighting::Lighting,
        slope_variance: f32,
    ) -> [(&'static str, Uniform<'a>); 7] {
        [
            ("n_water", Uniform::Vec4(self.n)),
            ("sun_dir", Uniform::Vec3(light.sun_dir.to_array())),
            ("sun_radiance", Uniform::Vec4(self.sun_radiance)),
            ("sun_cos_radius", Uniform::Float(light.sun_cos_radius())),
            ("sun_irradiance", Uniform::Vec4(self.sun_irradiance)),
            ("slope_variance", Uniform::Float(slope_variance)),
            ("sky", Uniform::Texture(self.sky)),
        ]
    }
}

/// Size of the lat-long sky textures (upper hemisphere), texels.
pub const SKY_TEXTURE: [usize; 2] = [512, 128];

/// The sky of four bands as the lat-long texture `glsl/common/surface_light.glsl` samples
/// (`Lighting::sky_texture`; linear filtering, repeating in azimuth).
pub fn sky_texture(
    ctx: &Context,
    light: &crate::scene::lighting::Lighting,
    lambdas: &[f32],
) -> Result<crate::gl::Texture2d, GlError> {
    let data = light.sky_texture(lambdas, SKY_TEXTURE[0], SKY_TEXTURE[1]);
    let sampling = crate::gl::objects::Sampling {
        linear: true,
        repeat_s: true,
    };
    crate::gl::Texture2d::new(
        ctx,
        SKY_TEXTURE[0],
        SKY_TEXTURE[1],
        crate::gl::TextureFormat::Rgba32f,
        sampling,
        Some(&data),
    )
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
