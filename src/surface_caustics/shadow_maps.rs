//! The shadow maps of §5 and the objects' depth pass they share with the reflective caustics'
//! Z-buffer: each map holds the light-space depth dot(l, x) (metres) of the nearest object
//! along the light l — along the sun (shadows above the water; the surface vertices an object
//! hides from the sun let no light in), along the mean refracted sun (the parts under z = 0:
//! shadows in the water, §5.1) and along the mean reflected sun (the parts above z = 0: the
//! reflective caustics' shadows, §5.2). `glsl/surface_caustics/view.vert` + `depth.frag`;
//! `shadow.glsl`'s `lit` reads them.
use super::objects::SlicedObjects;
use crate::gl::{Clear, Context, FloatTarget, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::water_light::ShadowFrame;

crate::uniforms! {
    /// The uniforms of `view.vert` + `depth.frag` (CLIP 0): the objects' depth along a light.
    pub(super) struct DepthUniforms {
        /// World → the light's clip space (or the camera's), column-major.
        pub view_projection: glam::Mat4,
        /// Unit direction of the light: the depth written is dot(light_dir, x), metres.
        pub light_dir: glam::Vec3,
    }
}

crate::uniforms! {
    /// The uniforms of `view.vert` + `depth.frag` with CLIP 1: only a side of the water.
    pub(super) struct ClippedDepthUniforms {
        pub depth: DepthUniforms,
        /// 1: only the parts under z = 0; 2: only those above it.
        pub clip: i32,
    }
}

crate::uniforms! {
    /// `shadow.glsl`'s lookup in the sun's shadow map, as the programs name it.
    #[derive(Clone, Copy)]
    pub(super) struct SunShadowUniforms<'a> {
        /// The map: light-space depth of the nearest object, metres.
        pub sun_shadow: &'a Texture2d,
        /// World → the map's clip space ([`ShadowFrame::matrix`]).
        pub sun_shadow_matrix: glam::Mat4,
        /// Depth bias, metres.
        pub sun_shadow_bias: f32,
    }
}

crate::uniforms! {
    /// `shadow.glsl`'s lookup in the shadow map along the mean refracted sun.
    #[derive(Clone, Copy)]
    pub(super) struct WaterShadowUniforms<'a> {
        /// The map: light-space depth of the nearest object, metres.
        pub water_shadow: &'a Texture2d,
        /// World → the map's clip space ([`ShadowFrame::matrix`]).
        pub water_shadow_matrix: glam::Mat4,
        /// Unit direction of the refracted sun.
        pub water_shadow_dir: glam::Vec3,
        /// Depth bias, metres.
        pub water_shadow_bias: f32,
    }
}

/// What a shadow map holds where no object is: far beyond every depth.
const FAR: Clear = Clear {
    color: Some([1e30; 4]),
    depth: Some(1.0),
    stencil: Some(0),
};

/// The objects' depth along a light into the three shadow maps.
pub(super) struct ShadowMaps {
    /// Every part of the objects (the sun's map; the reflective caustics' Z-buffer).
    pub depth: Program<DepthUniforms>,
    /// Only the parts on one side of the water (the other two maps).
    clipped: Program<ClippedDepthUniforms>,
    /// The maps (one float a texel): along the sun, the refracted sun, the reflected sun.
    pub sun_map: FloatTarget,
    pub water_map: FloatTarget,
    pub reflection_map: FloatTarget,
}

impl ShadowMaps {
    /// The programs, and three maps of `size`² texels.
    pub(super) fn new(ctx: &Context, size: usize) -> Result<ShadowMaps, GlError> {
        let depth = |clip: i32| {
            crate::glsl!("surface_caustics/depth.frag")
                .with_libraries(&[])
                .define("CLIP", clip)
        };
        Ok(ShadowMaps {
            depth: Program::new(ctx, crate::glsl!("surface_caustics/view.vert"), depth(0))?,
            clipped: Program::new(ctx, crate::glsl!("surface_caustics/view.vert"), depth(1))?,
            sun_map: FloatTarget::red(ctx, "sun shadow map", size, size)?,
            water_map: FloatTarget::red(ctx, "water shadow map", size, size)?,
            reflection_map: FloatTarget::red(ctx, "reflection shadow map", size, size)?,
        })
    }

    /// The sun's map: every part of the objects, along the sun (`frame`).
    pub(super) fn sun(&self, ctx: &Context, objects: &SlicedObjects, frame: &ShadowFrame) -> Result<(), GlError> {
        let mut pass = begin(
            ctx,
            "sun shadow map",
            "§5: objects' depth along the sun (shadows above the water, and on the surface)",
            &self.sun_map,
        )?;
        if let Some(g) = &objects.geometry {
            let (first, count) = objects.all;
            pass.draw_range(&self.depth, g, &depth_uniforms(frame), first, count)?;
        }
        pass.end()
    }

    /// The map along the mean refracted sun (`frame`): the objects' parts under z = 0 (only the
    /// triangles reaching there; the shader clips at z = 0 all the same).
    pub(super) fn water(&self, ctx: &Context, objects: &SlicedObjects, frame: &ShadowFrame) -> Result<(), GlError> {
        self.clipped_pass(
            ctx,
            (
                "water shadow map",
                "§5.1 shadows: objects under z = 0, depth along the mean refracted sun",
            ),
            &self.water_map,
            (objects, objects.below_water),
            frame,
            1,
        )
    }

    /// The map along the mean reflected sun (`frame`): the objects' parts above z = 0.
    pub(super) fn reflection(
        &self,
        ctx: &Context,
        objects: &SlicedObjects,
        frame: &ShadowFrame,
    ) -> Result<(), GlError> {
        self.clipped_pass(
            ctx,
            (
                "reflection shadow map",
                "§5.2 shadows: objects above z = 0, depth along the mean reflected sun",
            ),
            &self.reflection_map,
            (objects, objects.above_water),
            frame,
            2,
        )
    }

    fn clipped_pass(
        &self,
        ctx: &Context,
        (name, thesis): (&str, &str),
        target: &FloatTarget,
        (objects, (first, count)): (&SlicedObjects, (usize, usize)),
        frame: &ShadowFrame,
        clip: i32,
    ) -> Result<(), GlError> {
        let mut pass = begin(ctx, name, thesis, target)?;
        if let Some(g) = &objects.geometry {
            let u = ClippedDepthUniforms {
                depth: depth_uniforms(frame),
                clip,
            };
            pass.draw_range(&self.clipped, g, &u, first, count)?;
        }
        pass.end()
    }

    /// `shadow.glsl`'s lookup in the sun's map of frame `frame`.
    pub(super) fn sun_lookup(&self, frame: &ShadowFrame) -> SunShadowUniforms<'_> {
        SunShadowUniforms {
            sun_shadow: self.sun_map.color(),
            sun_shadow_matrix: frame.matrix,
            sun_shadow_bias: frame.bias,
        }
    }

    /// `shadow.glsl`'s lookup in the map along the refracted sun of frame `frame`.
    pub(super) fn water_lookup(&self, frame: &ShadowFrame) -> WaterShadowUniforms<'_> {
        WaterShadowUniforms {
            water_shadow: self.water_map.color(),
            water_shadow_matrix: frame.matrix,
            water_shadow_dir: frame.dir,
            water_shadow_bias: frame.bias,
        }
    }
}

fn depth_uniforms(frame: &ShadowFrame) -> DepthUniforms {
    DepthUniforms {
        view_projection: frame.matrix,
        light_dir: frame.dir,
    }
}

fn begin<'a>(ctx: &'a Context, name: &'a str, thesis: &'a str, target: &'a FloatTarget) -> Result<Pass<'a>, GlError> {
    Pass::begin(
        ctx,
        PassDesc {
            name,
            thesis,
            target,
            clear: FAR,
            state: RenderState::OPAQUE_DEPTH, // the nearest object's depth in every texel
        },
    )
}
