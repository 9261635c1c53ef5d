//! The sea floor as `glsl/sea_colour/floor.glsl` reads it ([`Bathymetry`], mirrored there):
//! its uniforms, and the height map's depths as a texture.
use super::model::Bathymetry;
use crate::gl::objects::Sampling;
use crate::gl::{Context, GlError, Texture2d, TextureFormat};

crate::uniforms! {
    /// The uniforms of `glsl/sea_colour/floor.glsl`.
    pub(super) struct FloorUniforms<'a> {
        /// 0 none, 1 constant depth, 2 slope, 3 depth map.
        pub(super) floor_kind: i32,
        /// Slope: (d0, origin x, origin y, 0); map: (min x, min y, max x, max y); metres.
        pub(super) floor_plane: [f32; 4],
        /// Slope: (gradient x, gradient y, d_min, d_max); map: (cell x, cell y, max depth, 0);
        /// metres (the gradient dimensionless).
        pub(super) floor_slope: [f32; 4],
        /// The map's depths, metres (R32F; 1×1 for the other floors).
        pub(super) floor_map: &'a Texture2d,
        /// The map's samples in x, y.
        pub(super) floor_map_size: [f32; 2],
    }
}

/// The floor as `floor.glsl` takes it: a height map's depths as a linearly filtered R32F
/// texture (1×1 for the other floors) and the floor's parameters.
pub(super) struct FloorMap {
    texture: Texture2d,
    size: [f32; 2],
    kind: i32,
    plane: [f32; 4],
    slope: [f32; 4],
}

impl FloorMap {
    /// Uploads `bathy`'s depth map (if it has one).
    pub(super) fn new(ctx: &Context, bathy: &Bathymetry) -> Result<FloorMap, GlError> {
        let (nx, ny, linear, depths) = match bathy {
            Bathymetry::Grid(g) => (g.nx, g.ny, true, &g.depths[..]),
            _ => (1, 1, false, &[0.0][..]),
        };
        let sampling = Sampling {
            linear,
            repeat_s: false,
        };
        let (kind, plane, slope) = match *bathy {
            Bathymetry::Infinite => (0, [0.0; 4], [0.0; 4]),
            Bathymetry::Grid(ref g) => (
                3,
                [g.min.x, g.min.y, g.max.x, g.max.y],
                [g.cell().x, g.cell().y, g.max_depth(), 0.0],
            ),
            Bathymetry::Constant(d) => (1, [d, 0.0, 0.0, 0.0], [0.0; 4]),
            Bathymetry::Slope {
                origin,
                d0,
                gradient,
                d_min,
                d_max,
            } => (2, [d0, origin.x, origin.y, 0.0], [gradient.x, gradient.y, d_min, d_max]),
        };
        Ok(FloorMap {
            texture: Texture2d::new(ctx, nx, ny, TextureFormat::R32f, sampling, Some(depths))?,
            size: [nx as f32, ny as f32],
            kind,
            plane,
            slope,
        })
    }

    /// `floor.glsl`'s uniforms.
    pub(super) fn uniforms(&self) -> FloorUniforms<'_> {
        FloorUniforms {
            floor_kind: self.kind,
            floor_plane: self.plane,
            floor_slope: self.slope,
            floor_map: &self.texture,
            floor_map_size: self.size,
        }
    }
}
