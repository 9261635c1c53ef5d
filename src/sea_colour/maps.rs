//! Where the maps of §3 live, and the uniforms their programs share.
//!
//! Every map is a texture on the surface grid (texel (i, j) ↔ grid vertex (i·s, j·s), s =
//! `sea_colour.map_stride`); the maps of the K sample planes are the tiles of an atlas, plane k
//! in tile k. The sample planes lie at depths z_k = (k + ½) Δz (metres). `atlas.vert` draws one
//! quad per instance over one tile; `maps.glsl` finds the sample points and looks up β.
use crate::gl::objects::Sampling;
use crate::gl::{Context, FloatTarget, Geometry, GlError, Primitive, Texture2d, TextureFormat};
use crate::scene::Scene;

/// The largest optical thickness c_min Δz of one sample plane's slab of water.
///
/// Each plane stands for a slab of the view ray, and the attenuation map integrates the slab
/// assuming the light scattered inside it falls off with depth as the sun's beam does
/// (`attenuation.frag`). That holds for single scattering of the sun, not for the sky's beams
/// nor for the second order (which rises from the surface, z ln z, and falls off more slowly
/// than the sun's beam); the error grows with the slab's optical thickness: light scattered in
/// water with c = 10 m⁻¹ dies within 0.3 m, inside one 2 m slab.
const MAX_SLAB_OPTICAL_DEPTH: f32 = 0.1;

/// The sample planes' spacing Δz, metres: `sea_colour.spacing`, reduced where the clearest
/// band's slab (c_min in m⁻¹) would be optically thicker than [`MAX_SLAB_OPTICAL_DEPTH`]. The
/// planes then span K × 0.1 optical depths of that band or more (24 planes: 2.4, where the light
/// scattered toward the eye has fallen to e^{−2.4 (1 + μ_v/μ_s)} < 1%); the deepest plane's slab
/// runs on to the floor or to infinity.
fn plane_spacing(spacing: f32, c_min: f32) -> f32 {
    spacing.min(MAX_SLAB_OPTICAL_DEPTH / c_min)
}

/// The sample planes and the maps' texels.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Layout {
    /// Texels of one map: the grid vertices kept in x and y (`cells / map_stride + 1`).
    pub(super) grid: [usize; 2],
    /// Tiles of a plane atlas across and down (⌈√K⌉ across).
    pub(super) tiles: [usize; 2],
    /// Sample planes K.
    pub(super) planes: usize,
    /// Their spacing Δz, metres ([`plane_spacing`]).
    pub(super) spacing: f32,
}

impl Layout {
    /// The layout of `scene`'s maps, `c_min` the clearest band's attenuation (m⁻¹).
    pub(super) fn new(scene: &Scene, c_min: f32) -> Layout {
        let p = &scene.sea_colour;
        let cells = scene.surface.cells;
        let tx = (p.planes as f32).sqrt().ceil() as usize;
        Layout {
            grid: [cells[0] / p.map_stride + 1, cells[1] / p.map_stride + 1],
            tiles: [tx, p.planes.div_ceil(tx)],
            planes: p.planes,
            spacing: plane_spacing(p.spacing, c_min),
        }
    }

    /// The planes' depths z_k = (k + ½) Δz, metres.
    pub(super) fn depths(&self) -> Vec<f32> {
        (0..self.planes).map(|k| (k as f32 + 0.5) * self.spacing).collect()
    }

    /// Size of a plane atlas, texels.
    pub(super) fn atlas_size(&self) -> [usize; 2] {
        [self.tiles[0] * self.grid[0], self.tiles[1] * self.grid[1]]
    }

    /// `atlas.vert`'s uniforms for a plane atlas drawn with `per_tile` instances a tile.
    pub(super) fn atlas(&self, per_tile: usize) -> AtlasUniforms {
        self.atlas_of(self.tiles, per_tile)
    }

    /// `atlas.vert`'s uniforms for an atlas of `tiles` maps of this grid.
    pub(super) fn atlas_of(&self, tiles: [usize; 2], per_tile: usize) -> AtlasUniforms {
        AtlasUniforms {
            tiles: tiles.map(|t| t as i32),
            grid: self.grid.map(|g| g as i32),
            per_tile: per_tile as i32,
        }
    }
}

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/atlas.vert` (and `second.vert`): instance i covers tile
    /// i / per_tile of an atlas.
    pub(super) struct AtlasUniforms {
        /// Tiles across and down.
        pub(super) tiles: [i32; 2],
        /// Texels of one tile (map grid vertices in x and y).
        pub(super) grid: [i32; 2],
        /// Instances per tile.
        pub(super) per_tile: i32,
    }
}

crate::uniforms! {
    /// The sample points of `glsl/sea_colour/maps.glsl` (step 1, [`super::samples`]).
    pub(super) struct SampleUniforms<'a> {
        /// Per map texel: the surface vertex V (xyz, metres) and the distance along the
        /// refracted ray to the floor (w, metres; 1e30 none).
        pub(super) sample_origin: &'a Texture2d,
        /// Per map texel: the refracted viewing direction t (xyz, unit) and whether there is one (w).
        pub(super) sample_dir: &'a Texture2d,
        /// Δz, metres.
        pub(super) plane_spacing: f32,
    }
}

crate::uniforms! {
    /// The VSF table of `glsl/sea_colour/maps.glsl`'s `vsf()`.
    pub(super) struct VsfUniforms<'a> {
        /// β per band (m⁻¹ sr⁻¹) at u = sin(θ/2) ∈ [0, 1] (`tables::vsf_table`).
        pub(super) vsf_table: &'a Texture2d,
        /// (entries, 0, 0, 0).
        pub(super) vsf_size: [f32; 4],
    }
}

crate::uniforms! {
    /// The beams in the water (`model::water_lights`) as the programs read them.
    pub(super) struct BeamUniforms<'a> {
        /// Column j: row 0 (direction of travel xyz, μ), row 1 the perpendicular irradiance per
        /// band, W m⁻² nm⁻¹ (`tables::beam_texture`).
        pub(super) beams: &'a Texture2d,
        /// Beams in the texture.
        pub(super) beam_count: i32,
    }
}

/// The unit quad `atlas.vert` places on a tile (location 0, vec2).
pub(super) fn tile_quad(ctx: &Context) -> Result<Geometry, GlError> {
    let corners = [0., 0., 1., 0., 1., 1., 0., 0., 1., 1., 0., 1.];
    Geometry::new(ctx, "map tile quad", Primitive::Triangles, &[(0, 2, &corners)], None)
}

/// A `w` × `h` RGBA32F texture of `data` (row 0 at the bottom), filtered linearly or not.
pub(super) fn rgba(ctx: &Context, w: usize, h: usize, linear: bool, data: &[f32]) -> Result<Texture2d, GlError> {
    let sampling = Sampling {
        linear,
        repeat_s: false,
    };
    Texture2d::new(ctx, w, h, TextureFormat::Rgba32f, sampling, Some(data))
}

/// An RGBA32F target of `size` texels named `name`.
pub(super) fn target(ctx: &Context, name: &str, size: [usize; 2]) -> Result<FloatTarget, GlError> {
    FloatTarget::new(ctx, name, size[0], size[1])
}
