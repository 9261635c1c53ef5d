//! Step 1, the sample points (CPU, every frame): at each map texel's surface grid vertex V the
//! viewing ray is refracted with the vertex normal into t; V, t and the distance along t to the
//! floor are uploaded, and `maps.glsl` finds the sample point on plane k as
//! P_k = V + t (V.z + z_k) / (−t.z).
use super::data::SceneData;
use super::maps::{rgba, SampleUniforms};
use crate::gl::{Context, GlError, Texture2d};
use crate::optics::interface::refract;
use crate::scene::Scene;

/// The per-texel sample data of one frame, on the map grid.
pub(super) struct SamplePoints {
    /// V (xyz, metres) and the distance along t to the floor (w, metres; 1e30 none).
    origin: Texture2d,
    /// t (xyz, unit, downward) and 1 where the vertex has a refracted ray (w; else all 0).
    dir: Texture2d,
    /// Δz, metres.
    spacing: f32,
}

impl SamplePoints {
    /// Refracts the camera's ray at every map texel's vertex of `data`'s mesh.
    pub(super) fn new(ctx: &Context, scene: &Scene, data: &SceneData) -> Result<SamplePoints, GlError> {
        let f = scene.camera.frame(scene.image.width as f32 / scene.image.height as f32);
        let m = &data.model;
        let [w, h] = m.layout.grid;
        let stride = scene.sea_colour.map_stride;
        let (mut origin, mut dir) = (vec![0f32; w * h * 4], vec![0f32; w * h * 4]);
        for i in 0..w * h {
            let vi = data.mesh.vertex_index((i % w) * stride, (i / w) * stride);
            let (v, nrm) = (&data.mesh.positions[vi], &data.mesh.normals[vi]);
            let d = if f.orthographic {
                f.forward
            } else {
                (*v - f.position).normalize()
            };
            let n = if d.dot(*nrm) > 0.0 { -*nrm } else { *nrm };
            let t = refract(d, n, 1.0 / m.n_path).filter(|t| t.z < -1e-6);
            let floor = t.and_then(|t| m.bathy.ray_distance(*v, t)).unwrap_or(1e30);
            origin[i * 4..i * 4 + 4].copy_from_slice(&[v.x, v.y, v.z, floor]);
            if let Some(t) = t {
                dir[i * 4..i * 4 + 4].copy_from_slice(&[t.x, t.y, t.z, 1.0]);
            }
        }
        Ok(SamplePoints {
            origin: rgba(ctx, w, h, false, &origin)?,
            dir: rgba(ctx, w, h, false, &dir)?,
            spacing: m.layout.spacing,
        })
    }

    /// `maps.glsl`'s sample-point uniforms.
    pub(super) fn uniforms(&self) -> SampleUniforms<'_> {
        SampleUniforms {
            sample_origin: &self.origin,
            sample_dir: &self.dir,
            plane_spacing: self.spacing,
        }
    }
}
