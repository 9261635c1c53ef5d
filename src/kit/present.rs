//! A frame into the host's own texture or framebuffer: [`IntoHost`], a [`GroupSink`] that adds
//! each band group's radiance, converted to linear sRGB, to a [`HostTarget`] with one additive
//! full-screen pass per group (`glsl/kit/present.frag`).
//!
//! For group g (bands 4g … 4g + 3, [`super::band_groups`]) and pixel p,
//!
//! ```text
//! rgb(p) += Σ_k w_{4g+k} · L_{4g+k}(p),   alpha(p) += 1 for g = 0, 0 after,
//! ```
//!
//! with L_b the band's spectral radiance (W m⁻² sr⁻¹ nm⁻¹) and w_b its linear sRGB weights,
//! white correction included ([`SpectralToRgb::weights`]): the linear map
//! [`SpectralToRgb::to_linear_srgb`] applies, summed group by group. A target cleared to 0
//! beforehand ends with the library's own image ([`crate::pipeline::Pipeline::render`], linear
//! sRGB, README "Output and units") in GL's row order (row 0 at the bottom) and alpha 1.
use crate::gl::{
    Clear, Context, FloatTarget, Geometry, GlError, HostTarget, Pass, PassDesc, Program, RenderState, Texture2d,
};
use crate::optics::spectrum::{Bands, SpectralToRgb};

use super::{GroupSink, Timer};

crate::uniforms! {
    /// The uniforms of `glsl/common/fullscreen.vert` + `glsl/kit/present.frag`.
    pub struct PresentUniforms<'a> {
        /// The group's radiance, one band a channel (W m⁻² sr⁻¹ nm⁻¹), the host target's size.
        pub group_radiance: &'a Texture2d,
        /// Rows 0–2: the group's 3 × 4 block of the spectral → linear sRGB map (column k: band
        /// 4g + k's weights, 0 for the last group's padding); row 3: 0.
        pub to_linear_srgb: glam::Mat4,
        /// The drawn rectangle's lower-left corner in the host's target, pixels.
        pub origin: [i32; 2],
        /// Added to the target's alpha: 1 for group 0, 0 for the others.
        pub alpha: f32,
    }
}

/// Each group's pass: additive blending (ONE, ONE) onto what the target holds, no depth or
/// stencil.
pub const ADD_GROUP: RenderState = RenderState::ADDITIVE;

/// A [`GroupSink`] that adds the frame, in linear sRGB, to a texture or framebuffer the host
/// owns (see the module docs).
pub struct IntoHost {
    target: HostTarget,
    program: Program<PresentUniforms<'static>>,
    quad: Geometry,
    /// Per band group, [`PresentUniforms::to_linear_srgb`].
    blocks: Vec<glam::Mat4>,
}

impl IntoHost {
    /// Compiles the pass for `target`, converting the scene's `bands` (the scene the pipeline
    /// renders: [`crate::scene::Scene::bands`]). Runs as a guest in the context
    /// ([`Context::as_guest`]).
    pub fn new(ctx: &Context, target: HostTarget, bands: &Bands) -> Result<IntoHost, GlError> {
        ctx.as_guest(|| {
            Ok(IntoHost {
                target,
                program: Program::new(
                    ctx,
                    crate::glsl!("common/fullscreen.vert"),
                    crate::glsl!("kit/present.frag"),
                )?,
                quad: Geometry::fullscreen_quad(ctx)?,
                blocks: blocks(bands),
            })
        })
    }

    /// Takes the bands of a new scene (after [`crate::pipeline::Pipeline::set_scene`] with other
    /// bands).
    pub fn set_bands(&mut self, bands: &Bands) {
        self.blocks = blocks(bands);
    }

    /// The host's target.
    pub fn target(&self) -> &HostTarget {
        &self.target
    }
}

/// Per band group, the 3 × 4 block of [`SpectralToRgb::weights`] as a column-major mat4.
fn blocks(bands: &Bands) -> Vec<glam::Mat4> {
    let weights = SpectralToRgb::new(bands).weights();
    weights
        .chunks(4)
        .map(|group| {
            let column = |k: usize| {
                group
                    .get(k)
                    .map_or(glam::Vec4::ZERO, |w| glam::Vec4::new(w[0], w[1], w[2], 0.0))
            };
            glam::Mat4::from_cols(column(0), column(1), column(2), column(3))
        })
        .collect()
}

impl GroupSink for IntoHost {
    fn take(&mut self, ctx: &Context, timer: &mut Timer, group: usize, target: &FloatTarget) -> Result<(), GlError> {
        let Some(&to_linear_srgb) = self.blocks.get(group) else {
            return Err(GlError::Invalid(format!(
                "IntoHost: band group {group} of a scene with {} (set_bands after a scene with other bands)",
                self.blocks.len()
            )));
        };
        let host = &self.target;
        if (target.width, target.height) != (host.width(), host.height()) {
            return Err(GlError::Invalid(format!(
                "IntoHost: the frame is {}x{}, `{}` is {}x{}",
                target.width,
                target.height,
                host.name,
                host.width(),
                host.height()
            )));
        }
        let [x, y] = host.origin();
        let uniforms = PresentUniforms {
            group_radiance: target.color(),
            to_linear_srgb,
            origin: [x as i32, y as i32],
            alpha: if group == 0 { 1.0 } else { 0.0 },
        };
        timer.time(ctx, "present (into the host's target)", || {
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "present: band group → linear sRGB, added to the host's target",
                    thesis: "— (embedding: the frame in the host's texture or framebuffer)",
                    target: host,
                    clear: Clear::NONE,
                    state: ADD_GROUP,
                },
            )?;
            pass.draw(&self.program, &self.quad, &uniforms, 1)?;
            pass.end()
        })
    }
}
