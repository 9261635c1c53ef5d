//! The camera: a pinhole (perspective) or orthographic camera anywhere above or below the
//! water. The GPU passes and the CPU reference build the ray through a pixel centre the same
//! way ([`Camera::ray`], mirrored in `glsl/common/camera.glsl` conventions): image row 0 is the
//! top, NDC y = 1 − 2 (row + ½) / height.
use glam::{Mat4, Vec3};

/// How the camera maps directions to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// A pinhole camera.
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
    },
    /// Parallel rays along the view direction.
    Orthographic {
        /// Height of the view, metres.
        height: f32,
    },
}

/// The camera (`[camera]`), world space, metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Eye position, metres.
    pub position: Vec3,
    /// The point the camera looks at, metres.
    pub look_at: Vec3,
    /// Up direction (not parallel to the view direction; need not be unit).
    pub up: Vec3,
    /// Near clip distance, metres.
    pub near: f32,
    /// Far clip distance, metres.
    pub far: f32,
}

/// The camera's orthonormal frame and image-plane half extents, as uniforms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraFrame {
    /// Eye position, metres.
    pub position: Vec3,
    /// Unit view direction.
    pub forward: Vec3,
    /// Unit image-right direction.
    pub right: Vec3,
    /// Unit image-up direction.
    pub up: Vec3,
    /// Half width and half height of the image plane: at distance 1 (perspective, i.e. tan of
    /// the half angles) or in metres (orthographic).
    pub half: [f32; 2],
    /// Whether rays are parallel (orthographic) rather than from the eye.
    pub orthographic: bool,
}

impl Camera {
    /// The orthonormal frame for an image of `aspect` = width / height.
    pub fn frame(&self, aspect: f32) -> CameraFrame {
        let forward = (self.look_at - self.position).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let (half_h, ortho) = match self.projection {
            Projection::Perspective { fov_y } => ((fov_y * 0.5).tan(), false),
            Projection::Orthographic { height } => (height * 0.5, true),
        };
        CameraFrame {
            position: self.position,
            forward,
            right,
            up,
            half: [half_h * aspect, half_h],
            orthographic: ortho,
        }
    }

    /// World → eye matrix (right-handed, looking down −z).
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.position, self.look_at, self.up)
    }

    /// GL clip-space projection (z in −1..1).
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective { fov_y } => Mat4::perspective_rh_gl(fov_y, aspect, self.near, self.far),
            Projection::Orthographic { height } => {
                let (hw, hh) = (height * 0.5 * aspect, height * 0.5);
                Mat4::orthographic_rh_gl(-hw, hw, -hh, hh, self.near, self.far)
            }
        }
    }

    /// World → GL clip space for an image of `aspect` = width / height.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection_matrix(aspect) * self.view()
    }

    /// The ray (origin, unit direction) through the centre of pixel (x, y), row 0 at the top.
    pub fn ray(&self, x: f32, y: f32, width: usize, height: usize) -> (Vec3, Vec3) {
        let f = self.frame(width as f32 / height as f32);
        let nx = 2.0 * (x + 0.5) / width as f32 - 1.0;
        let ny = 1.0 - 2.0 * (y + 0.5) / height as f32;
        f.ray_ndc(nx, ny)
    }
}

impl CameraFrame {
    /// The ray through normalised device coordinates (nx, ny) ∈ [−1, 1]².
    pub fn ray_ndc(&self, nx: f32, ny: f32) -> (Vec3, Vec3) {
        let offset = self.right * (nx * self.half[0]) + self.up * (ny * self.half[1]);
        if self.orthographic {
            (self.position + offset, self.forward)
        } else {
            (self.position, (self.forward + offset).normalize())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam(p: Projection) -> Camera {
        Camera {
            projection: p,
            position: Vec3::new(1.0, -8.0, 3.0),
            look_at: Vec3::ZERO,
            up: Vec3::Z,
            near: 0.1,
            far: 100.0,
        }
    }

    /// The ray through a pixel projects back onto that pixel's centre with the GL matrices.
    #[test]
    fn rays_agree_with_projection_matrices() {
        for p in [
            Projection::Perspective { fov_y: 0.9 },
            Projection::Orthographic { height: 6.0 },
        ] {
            let c = cam(p);
            let (w, h) = (64, 48);
            let vp = c.view_projection(w as f32 / h as f32);
            for &(x, y) in &[(0.0, 0.0), (10.0, 40.0), (63.0, 47.0), (31.5, 23.5)] {
                let (o, d) = c.ray(x, y, w, h);
                let p = vp.project_point3(o + d * 5.0);
                let ex = 2.0 * (x + 0.5) / w as f32 - 1.0;
                let ey = 1.0 - 2.0 * (y + 0.5) / h as f32;
                assert!(
                    (p.x - ex).abs() < 1e-4 && (p.y - ey).abs() < 1e-4,
                    "{p:?} vs ({ex},{ey})"
                );
            }
        }
    }
}
