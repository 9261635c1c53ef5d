//! The camera of a frame, as every pass takes it.
use glam::Mat4;

use crate::kit::Camera;
use crate::scene::camera::CameraFrame;
use crate::scene::Scene;

/// The scene's camera on its image.
pub(super) struct View {
    /// The image (every target but the shadow map), pixels.
    pub(super) size: (usize, usize),
    /// The eye's frame.
    pub(super) frame: CameraFrame,
    /// World → clip, column-major.
    pub(super) view_projection: Mat4,
}

impl View {
    pub(super) fn of(scene: &Scene) -> View {
        let (w, h) = (scene.image.width, scene.image.height);
        let aspect = w as f32 / h as f32;
        View {
            size: (w, h),
            frame: scene.camera.frame(aspect),
            view_projection: scene.camera.view_projection(aspect),
        }
    }

    /// The uniforms of `glsl/common/camera.glsl`.
    pub(super) fn camera(&self) -> Camera {
        Camera::new(&self.frame, self.size.0, self.size.1)
    }
}
