//! Step 5b, the image (`glsl/sea_colour/image.vert` + `image.frag`, with the camera, the light
//! at the surface and the floor): per band, the radiance reaching the eye,
//!
//!   L = R (L_sky + L_sun) + T / n² [ S + ρ/π E_floor e^{−c s_floor} ]     (W m⁻² sr⁻¹ nm⁻¹)
//!
//! R the Fresnel reflectance at the surface normal, T = 1 − R, S the integrated scattering map
//! (`integrate.rs`) at the fragment's place on the surface grid, and the floor hit by the
//! fragment's own refracted ray at distance s_floor (metres), lit by the beams (E_floor).
//! First the flat sea beyond the mesh and the sky (a full-screen pass), then the mesh.
//!
//! **Reading S** ([`MapReading`]). The map holds S at every `map_stride`-th grid vertex, where
//! the thesis computes the sample points; between them the image reads it bilinearly, as
//! graphics hardware reads per-vertex values (the thesis method), or by Catmull-Rom
//! interpolation (the corrected method).
//! The bilinear read is continuous but its slope jumps on every grid line of the map, and on a
//! sea as smooth as figure 3(a) the jumps show as straight seams: streaks along the lines of
//! constant x and rectangular blocks one map cell in size. Catmull-Rom passes through the same
//! values with a continuous slope (`tests/sea_colour_seams.rs`; README §3).
use super::data::{Group, SceneData};
use super::floor::FloorUniforms;
use super::kept::Kept;
use super::maps::{self, BeamUniforms};
use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Program, RenderState, Texture2d};
use crate::kit::{Camera, SurfaceLight, SurfaceLightUniforms};
use crate::scene::{BottomPattern, Method, Scene};

/// How the image reads the integrated scattering map between the grid vertices that hold it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapReading {
    /// Bilinear between the four vertices around the fragment: the thesis's per-vertex values
    /// as graphics hardware interpolates them; seams on every grid line of the map.
    Bilinear,
    /// Catmull-Rom over the 4 × 4 vertices around the fragment: the same values at the
    /// vertices, the slope continuous across the grid lines (no seams).
    CatmullRom,
}

impl MapReading {
    /// The method's reading: bilinear (thesis), Catmull-Rom (corrected).
    pub fn of(method: Method) -> MapReading {
        match method {
            Method::Thesis => MapReading::Bilinear,
            Method::Corrected => MapReading::CatmullRom,
        }
    }
}

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/image.vert` + `image.frag`.
    pub(super) struct ImageUniforms<'a> {
        /// The camera (`glsl/common/camera.glsl`).
        pub(super) camera: Camera,
        /// The sun and sky at the surface (`glsl/common/surface_light.glsl`).
        pub(super) light: SurfaceLightUniforms<'a>,
        /// The floor (`glsl/sea_colour/floor.glsl`).
        pub(super) floor: FloorUniforms<'a>,
        /// The beams in the water, which light the floor.
        pub(super) beams: BeamUniforms<'a>,
        /// World → clip, column-major.
        pub(super) view_projection: glam::Mat4,
        /// The mesh (true) or the full-screen pass beyond it (false).
        pub(super) from_mesh: bool,
        /// The band-mean refractive index, for the refracted ray.
        pub(super) n_path: f32,
        /// c per band, m⁻¹.
        pub(super) attenuation: [f32; 4],
        /// S on the map grid.
        pub(super) scattering: &'a Texture2d,
        /// Map grid vertices in x, y.
        pub(super) grid: [i32; 2],
        /// The mesh's extent (min x, min y, max x, max y), metres.
        pub(super) grid_extent: [f32; 4],
        /// ρ per band (0: no floor).
        pub(super) floor_albedo: [f32; 4],
        /// 1: the ripple pattern modulates ρ.
        pub(super) floor_pattern: i32,
    }
}

const THESIS: &str =
    "§3: light from the sea — Fresnel reflection, the scattering maps integrated along the view ray, the floor";

/// Beyond the mesh: every pixel written, no depth.
const BEYOND: RenderState = RenderState::OVERWRITE;

/// The mesh over it, nearest facet first.
const MESH: RenderState = RenderState::OPAQUE_DEPTH;

/// Step 5b: its program (the map read as its [`MapReading`] says, `CATMULL_ROM_READ`), the
/// full-screen quad, and the radiance target (image size).
pub(super) struct ImagePass {
    program: Kept<MapReading, Program<ImageUniforms<'static>>>,
    quad: Kept<(), Geometry>,
    image: Kept<[usize; 2], FloatTarget>,
}

impl ImagePass {
    /// The pass for an image of `size` pixels reading the map as `reading` says, keeping what
    /// `old` has.
    pub(super) fn new(
        ctx: &Context,
        size: [usize; 2],
        reading: MapReading,
        old: Option<&ImagePass>,
    ) -> Result<ImagePass, GlError> {
        let libraries = [
            crate::glsl!("common/camera.glsl"),
            crate::glsl!("common/surface_light.glsl"),
            crate::glsl!("sea_colour/floor.glsl"),
        ];
        Ok(ImagePass {
            program: Kept::reuse(old.map(|o| &o.program), reading, |&r| {
                Program::new(
                    ctx,
                    crate::glsl!("sea_colour/image.vert"),
                    crate::glsl!("sea_colour/image.frag")
                        .with_libraries(&libraries)
                        .define("CATMULL_ROM_READ", (r == MapReading::CatmullRom) as i32),
                )
            })?,
            quad: Kept::reuse(old.map(|o| &o.quad), (), |_| Geometry::fullscreen_quad(ctx))?,
            image: Kept::reuse(old.map(|o| &o.image), size, |&s| maps::target(ctx, "radiance", s))?,
        })
    }

    /// The radiance of the last group drawn (four bands).
    pub(super) fn image(&self) -> &FloatTarget {
        &self.image
    }

    /// Step 5b for band group `g`, from the integrated map `scattering`.
    pub(super) fn run(
        &self,
        ctx: &Context,
        scene: &Scene,
        data: &SceneData,
        g: &Group,
        scattering: &Texture2d,
    ) -> Result<(), GlError> {
        let (w, h) = (scene.image.width, scene.image.height);
        let aspect = w as f32 / h as f32;
        let s = &scene.surface;
        let m = &data.model;
        let light = SurfaceLight {
            n: g.n,
            sun_radiance: g.sun_radiance,
            sun_irradiance: g.sun_irradiance,
            sky: &g.sky,
        };
        let pattern = scene
            .bottom
            .material()
            .is_some_and(|(_, p)| p == BottomPattern::Ripples);
        let mut uniforms = ImageUniforms {
            camera: Camera::new(&scene.camera.frame(aspect), w, h),
            light: light.typed(&m.lighting, s.slope_variance),
            floor: data.floor.uniforms(),
            beams: g.beam_uniforms(),
            view_projection: scene.camera.view_projection(aspect),
            from_mesh: false,
            n_path: m.n_path,
            attenuation: g.c,
            scattering,
            grid: m.layout.grid.map(|n| n as i32),
            grid_extent: [s.min.x, s.min.y, s.max.x, s.max.y],
            floor_albedo: g.albedo,
            floor_pattern: pattern as i32,
        };
        let desc = |name, clear, state| PassDesc {
            name,
            thesis: THESIS,
            target: &*self.image,
            clear,
            state,
        };
        let mut pass = Pass::begin(ctx, desc("image: sea beyond the grid + sky", Clear::ALL, BEYOND))?;
        pass.draw(&self.program, &self.quad, &uniforms, 1)?;
        pass.end()?;
        uniforms.from_mesh = true;
        let mut pass = Pass::begin(ctx, desc("image: surface mesh", Clear::NONE, MESH))?;
        pass.draw(&self.program, &data.surface, &uniforms, 1)?;
        pass.end()
    }
}
