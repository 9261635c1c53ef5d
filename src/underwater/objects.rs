//! The objects and the floor drawn by one program, `glsl/underwater/scene.{vert,frag}` (world
//! triangles with a normal and an albedo per vertex; the floor's albedo is the band's, times
//! the sand ripples), in four passes:
//!
//! - `shadow map` (§4.2 shadows): the objects' light-space depth s = r̄·x (metres) along the
//!   mean refracted sun ray r̄, orthographic ([`ShadowFrame`]);
//! - `G-buffer: normals, distance` (§4.2): the unit normal facing the eye and the distance t
//!   along the viewing ray (metres; 0 where no object or floor is seen);
//! - `G-buffer: albedo` (§4): the albedo per band;
//! - `caustics: objects' depth` (§4.2 figure 7 step 1): the objects' depth in the Z-buffer of
//!   the irradiance target, no colour.
use glam::{Mat4, Vec3};

use super::view::View;
use crate::gl::{Clear, CompareFunc, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState};
use crate::kit::Camera;
use crate::water_light::ShadowFrame;

crate::uniforms! {
    /// The uniforms of `glsl/underwater/scene.vert` + `scene.frag`.
    pub(super) struct SceneUniforms {
        /// The eye (the fragment's viewing ray).
        pub(super) camera: Camera,
        /// World → clip: the camera's, or the shadow map's.
        pub(super) view_projection: Mat4,
        /// What the fragment writes ([`Mode`]).
        pub(super) mode: i32,
        /// The floor's albedo per band.
        pub(super) floor_albedo: [f32; 4],
        /// 1 where sand ripples modulate the floor's albedo.
        pub(super) floor_pattern: i32,
        /// Unit direction of the shadow map's light.
        pub(super) light_dir: Vec3,
    }
}

/// What `scene.frag` writes (its `mode`).
#[derive(Clone, Copy)]
enum Mode {
    /// The unit normal facing the eye (xyz) and the distance along the viewing ray (w).
    NormalDistance = 0,
    /// The albedo per band.
    Albedo = 1,
    /// The light-space depth s = light_dir · x.
    LightDepth = 2,
}

/// Depth-tested opaque drawing (the shadow map, both G-buffers).
const DEPTH_DRAW: RenderState = RenderState::OPAQUE_DEPTH;

/// Figure 7 step 1: depth test and writes, no colour.
const DEPTH_ONLY: RenderState = RenderState::plain(None, Some(CompareFunc::Less), true, false);

/// The shadow map's clear: no occluder anywhere (depth 10³⁰ m).
const FAR: Clear = Clear {
    color: Some([1e30; 4]),
    depth: Some(1.0),
    stencil: Some(0),
};

/// What the passes draw and how the floor looks in the band group.
pub(super) struct Scenery<'a> {
    /// Every object (not the floor), merged.
    pub(super) objects: Option<&'a Geometry>,
    /// The floor grid.
    pub(super) floor: Option<&'a Geometry>,
    /// The floor's albedo per band of the group.
    pub(super) floor_albedo: [f32; 4],
    /// Whether sand ripples modulate the floor's albedo.
    pub(super) ripples: bool,
    /// The shadow map's frame.
    pub(super) shadow: &'a ShadowFrame,
}

/// The program of the four passes.
pub(super) struct ObjectPasses {
    program: Program<SceneUniforms>,
}

impl ObjectPasses {
    /// Compiles the pass's program(s).
    pub(super) fn new(ctx: &Context) -> Result<ObjectPasses, GlError> {
        Ok(ObjectPasses {
            program: Program::new(
                ctx,
                crate::glsl!("underwater/scene.vert"),
                crate::glsl!("underwater/scene.frag").with_libraries(&[crate::glsl!("common/camera.glsl")]),
            )?,
        })
    }

    /// `shadow map` into `target` (R32F): the objects only, seen along the light.
    pub(super) fn shadow_map(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        view: &View,
        s: &Scenery,
    ) -> Result<(), GlError> {
        let names = (
            "shadow map",
            "§4.2 shadows: objects' depth along the mean refracted sun ray (orthographic)",
        );
        let u = uniforms(view, s, Mode::LightDepth, s.shadow.matrix);
        self.run(ctx, names, target, (FAR, DEPTH_DRAW), &[s.objects], &u)
    }

    /// `G-buffer: normals, distance` into `target`.
    pub(super) fn normals_distance(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        view: &View,
        s: &Scenery,
    ) -> Result<(), GlError> {
        let names = (
            "G-buffer: normals, distance",
            "§4.2: object normals and eye distances for the caustic and shaft passes",
        );
        let u = uniforms(view, s, Mode::NormalDistance, view.view_projection);
        self.run(ctx, names, target, (Clear::ALL, DEPTH_DRAW), &[s.objects, s.floor], &u)
    }

    /// `G-buffer: albedo` into `target`.
    pub(super) fn albedo(&self, ctx: &Context, target: &FloatTarget, view: &View, s: &Scenery) -> Result<(), GlError> {
        let names = ("G-buffer: albedo", "§4: albedo per band of objects and floor");
        let u = uniforms(view, s, Mode::Albedo, view.view_projection);
        self.run(ctx, names, target, (Clear::ALL, DEPTH_DRAW), &[s.objects, s.floor], &u)
    }

    /// `caustics: objects' depth` into `target`'s Z-buffer (its colour cleared to 0).
    pub(super) fn objects_depth(
        &self,
        ctx: &Context,
        target: &FloatTarget,
        view: &View,
        s: &Scenery,
    ) -> Result<(), GlError> {
        let names = (
            "caustics: objects' depth",
            "§4.2 fig. 7 step 1: the objects' depth in the Z-buffer",
        );
        let u = uniforms(view, s, Mode::NormalDistance, view.view_projection);
        self.run(ctx, names, target, (Clear::ALL, DEPTH_ONLY), &[s.objects, s.floor], &u)
    }

    /// One pass: clear, then each of `draws` that exists with `u`.
    fn run(
        &self,
        ctx: &Context,
        (name, thesis): (&str, &str),
        target: &FloatTarget,
        (clear, state): (Clear, RenderState),
        draws: &[Option<&Geometry>],
        u: &SceneUniforms,
    ) -> Result<(), GlError> {
        let desc = PassDesc {
            name,
            thesis,
            target,
            clear,
            state,
        };
        let mut pass = Pass::begin(ctx, desc)?;
        for g in draws.iter().flatten() {
            pass.draw(&self.program, g, u, 1)?;
        }
        pass.end()
    }
}

fn uniforms(view: &View, s: &Scenery, mode: Mode, view_projection: Mat4) -> SceneUniforms {
    SceneUniforms {
        camera: view.camera(),
        view_projection,
        mode: mode as i32,
        floor_albedo: s.floor_albedo,
        floor_pattern: s.ripples as i32,
        light_dir: s.shadow.dir,
    }
}
