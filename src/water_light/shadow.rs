//! The shadow map's frame, shared by §4's and §5's caustics: an orthographic view along the
//! light, light-space depth in metres.
use glam::{Mat4, Vec2, Vec3};

/// The shadow map's frame: an orthographic view along the mean refracted sun direction `r`
/// covering the objects' bounds. Light-space depth is s = r·x (metres along the light).
#[derive(Clone, Copy, Debug)]
pub struct ShadowFrame {
    /// World → clip (x, y in −1..1 over the map; z from s).
    pub matrix: Mat4,
    /// Unit direction of the light (the view direction of the map).
    pub dir: Vec3,
    /// Depth bias, metres.
    pub bias: f32,
}

impl ShadowFrame {
    /// The frame along `r` (any length) around the objects' bounds `bounds` (metres; None: a
    /// 2 m cube at the origin) for a `size` × `size` texel map.
    pub fn new(r: Vec3, bounds: Option<(Vec3, Vec3)>, size: usize) -> ShadowFrame {
        let dir = r.normalize();
        let (lo, hi) = bounds.unwrap_or((Vec3::splat(-1.0), Vec3::splat(1.0)));
        let centre = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(1e-3) * 1.02;
        let up = if dir.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
        let view = Mat4::look_to_rh(centre - dir * 2.0 * radius, dir, up);
        let proj = Mat4::orthographic_rh_gl(-radius, radius, -radius, radius, 0.0, 4.0 * radius);
        ShadowFrame {
            matrix: proj * view,
            dir,
            // Two texels of slope-scaled slack (texel = 2 radius / size).
            bias: 4.0 * radius / size as f32 + 1e-3,
        }
    }

    /// Map coordinates (0..1, 0..1) of a world point.
    pub fn uv(&self, x: Vec3) -> Vec2 {
        let c = self.matrix.project_point3(x);
        Vec2::new(c.x * 0.5 + 0.5, c.y * 0.5 + 0.5)
    }

    /// Whether `x` lies behind the occluder depth `map_depth` stored at its texel.
    pub fn shadowed(&self, x: Vec3, map_depth: f32) -> bool {
        self.dir.dot(x) > map_depth + self.bias
    }
}
