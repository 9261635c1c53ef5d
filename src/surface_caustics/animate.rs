//! Animations (`[animation]`, `render --frames`): frame k of a scene is its state at
//! t = k / fps. §5 (figure 12a, the teapot dropped into water): the ripples of
//! `surface.kind = "ripples"` simulated from still water up to t (`surface::ripples`, the damped
//! wave equation excited by the volume the body pushes under the surface) and the dropped
//! object moved along its fall (`surface::ripples::DropParams`). Any other surface (the waves
//! of §3 and §4's figure 8) is the height field at `surface.time` = t: the caustic networks
//! and shafts move with the waves. Every frame is computed from t = 0 by the same steps, so a
//! frame is bit-identical whichever machine or shard renders it.
use glam::Vec3;

use crate::scene::{Scene, SceneError};
use crate::surface::{DropParams, HeightField, RippleAnimation, RippleParams, GRAVITY};

/// The frames of a scene.
pub struct Animation {
    base: Scene,
    ripples: Option<RippleAnimation>,
    drop: Option<(usize, DropParams, Vec3)>,
    fps: f32,
    frames: usize,
}

fn invalid(scene: &Scene, key: &str, expected: &str, found: impl ToString) -> crate::Error {
    SceneError::Invalid {
        file: format!("scene `{}`", scene.name),
        key: key.into(),
        expected: expected.into(),
        found: found.to_string(),
    }
    .into()
}

impl Animation {
    /// The frames of `scene` (`[animation]`; without one, 30 frames a second and one frame):
    /// its ripples simulated and its dropped object moved from t = 0.
    pub fn new(scene: &Scene) -> Result<Animation, crate::Error> {
        let (fps, frames, drop_spec) = match scene.animation {
            Some(a) => (a.fps, a.frames, a.drop),
            None => (30.0, 1, None),
        };
        let drop = match drop_spec {
            None => None,
            Some(d) => {
                let spec = &scene.objects[d.object];
                let mesh = crate::scene::models::load(spec)?;
                let (lo, hi) = mesh.bounds();
                // The body's reference point is the centre of its height (the model's origin
                // may be its base); `offset` takes it back to the object's position.
                let offset = Vec3::Z * (0.5 * (lo.z + hi.z) - spec.position.z);
                let rest = spec.position + offset;
                let params = DropParams {
                    start: rest + Vec3::Z * d.height,
                    rest_z: rest.z,
                    bottom: lo.z - rest.z,
                    top: hi.z - rest.z,
                    radius: 0.25 * ((hi.x - lo.x) + (hi.y - lo.y)),
                    gravity: GRAVITY,
                    water_drag: d.water_drag,
                };
                params.validate().map_err(|e| {
                    invalid(
                        scene,
                        "animation.drop",
                        "an object that starts above the water and rests with its lowest point under it",
                        e,
                    )
                })?;
                Some((d.object, params, offset))
            }
        };
        let ripples = match scene.surface.ripples {
            None => None,
            Some(r) => {
                let s = &scene.surface;
                let params = RippleParams {
                    min: s.min,
                    max: s.max,
                    cells: s.cells,
                    wave_speed: r.wave_speed,
                    damping: r.damping,
                };
                Some(
                    RippleAnimation::new(params, drop.as_ref().map(|d| d.1.clone()), fps)
                        .map_err(|e| invalid(scene, "surface.ripples", "valid ripple parameters", e))?,
                )
            }
        };
        Ok(Animation {
            base: scene.clone(),
            ripples,
            drop,
            fps,
            frames,
        })
    }

    /// Frames in the whole animation (`[animation] frames`, 1 without an animation).
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Frames a second.
    pub fn fps(&self) -> f32 {
        self.fps
    }

    /// The scene at frame k (t = k / fps).
    pub fn scene_at(&mut self, k: usize) -> Result<Scene, crate::Error> {
        let mut s = self.base.clone();
        let t = k as f32 / self.fps;
        if let Some(r) = &mut self.ripples {
            let frame = r
                .frame(k)
                .map_err(|e| invalid(&self.base, "surface.ripples", "a stable simulation", e))?;
            s.surface.field = HeightField::Ripples(std::sync::Arc::new(frame));
        }
        s.surface.time = t;
        if let Some((i, d, offset)) = &self.drop {
            s.objects[*i].position = d.position(t) - *offset;
        }
        Ok(s)
    }
}

/// A still render of an animated scene: the frame nearest `surface.time` (ripples start
/// still, so without this a ripple scene would render flat water).
pub fn at_time(scene: &mut Scene) -> Result<(), crate::Error> {
    if scene.surface.ripples.is_none() && scene.animation.is_none() {
        return Ok(());
    }
    let mut a = Animation::new(scene)?;
    let k = (scene.surface.time * a.fps()).round().max(0.0) as usize;
    *scene = a.scene_at(k)?;
    Ok(())
}
