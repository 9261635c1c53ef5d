//! The scene's light, by wavelength: the sun (a disc of [`SUN_ANGULAR_RADIUS`]) and the sky,
//! evaluated the same way for the GPU passes (as uniforms and sky textures) and the CPU
//! reference (directly).
use std::f32::consts::{FRAC_PI_2, TAU};

use glam::Vec3;

use super::{Scene, Sky};
use crate::optics::sky::{sun_direction, sun_irradiance, PreethamSky, SUN_ANGULAR_RADIUS};
use crate::optics::spectrum::d65;

/// The scene's sun and sky by wavelength (nm), evaluated for the GPU passes and the
/// reference alike.
pub struct Lighting {
    /// Unit direction toward the sun.
    pub sun_dir: Vec3,
    sun_e560: f32,
    sky: SkyEval,
}

enum SkyEval {
    None,
    Uniform(f32),
    Preetham(Box<PreethamSky>, f32),
}

impl Lighting {
    /// The light of `scene`'s `[sun]` and `[sky]`.
    pub fn new(scene: &Scene) -> Lighting {
        let sun_dir = sun_direction(scene.sun.zenith, scene.sun.azimuth);
        let sky = match scene.sky {
            Sky::None => SkyEval::None,
            Sky::Uniform { radiance } => SkyEval::Uniform(radiance),
            Sky::Preetham { turbidity, scale } => {
                SkyEval::Preetham(Box::new(PreethamSky::new(turbidity, sun_dir)), scale)
            }
        };
        Lighting {
            sun_dir,
            sun_e560: scene.sun.irradiance,
            sky,
        }
    }

    /// Solar spectral irradiance at `lambda` nm perpendicular to the rays, W m⁻² nm⁻¹.
    pub fn sun_irradiance(&self, lambda: f32) -> f32 {
        sun_irradiance(self.sun_e560, lambda)
    }

    /// Radiance inside the sun's disc at `lambda` nm: E / Ω_sun, Ω_sun = 2π (1 − cos r),
    /// W m⁻² sr⁻¹ nm⁻¹.
    pub fn sun_radiance(&self, lambda: f32) -> f32 {
        self.sun_irradiance(lambda) / self.sun_solid_angle()
    }

    /// Solid angle of the sun's disc, sr.
    pub fn sun_solid_angle(&self) -> f32 {
        TAU * (1.0 - SUN_ANGULAR_RADIUS.cos())
    }

    /// Cosine of the sun's angular radius.
    pub fn sun_cos_radius(&self) -> f32 {
        SUN_ANGULAR_RADIUS.cos()
    }

    /// Sky radiance along unit `dir` at `lambda` nm (no sun disc), W m⁻² sr⁻¹ nm⁻¹; zero below
    /// the horizon.
    pub fn sky(&self, dir: Vec3, lambda: f32) -> f32 {
        if dir.z <= 0.0 {
            return 0.0;
        }
        match &self.sky {
            SkyEval::None => 0.0,
            SkyEval::Uniform(l) => l * d65(lambda),
            SkyEval::Preetham(p, scale) => p.radiance(dir, lambda) * scale,
        }
    }

    /// Sky plus the sun's disc, as a ray leaving the scene along `dir` sees it at `lambda` nm,
    /// W m⁻² sr⁻¹ nm⁻¹.
    pub fn radiance(&self, dir: Vec3, lambda: f32) -> f32 {
        let sun = if dir.dot(self.sun_dir) >= self.sun_cos_radius() {
            self.sun_radiance(lambda)
        } else {
            0.0
        };
        self.sky(dir, lambda) + sun
    }

    /// The sky as a lat-long texture of four bands (RGBA, `lambdas` in nm), W m⁻² sr⁻¹ nm⁻¹:
    /// s = azimuth / 2π, t = zenith / (π/2), texel centres; row 0 (GL's bottom) at the zenith.
    /// Unused bands are zero.
    pub fn sky_texture(&self, lambdas: &[f32], width: usize, height: usize) -> Vec<f32> {
        let mut out = vec![0f32; width * height * 4];
        for j in 0..height {
            let zenith = (j as f32 + 0.5) / height as f32 * FRAC_PI_2;
            for i in 0..width {
                let az = (i as f32 + 0.5) / width as f32 * TAU;
                let d = Vec3::new(zenith.sin() * az.cos(), zenith.sin() * az.sin(), zenith.cos());
                for (k, &l) in lambdas.iter().enumerate().take(4) {
                    out[(j * width + i) * 4 + k] = self.sky(d, l);
                }
            }
        }
        out
    }

    /// ∫ over the sky hemisphere of L_sky(ω) · f(θ) cos θ dω at `lambda` nm, W m⁻² nm⁻¹, by the
    /// midpoint rule on a (θ, φ) grid (weights sin θ Δθ Δφ); f is a transfer factor by zenith
    /// angle θ (radians).
    pub fn sky_integral(&self, lambda: f32, f: impl Fn(f32) -> f32) -> f32 {
        let (nt, np) = (48, 96);
        let (dt, dp) = (FRAC_PI_2 / nt as f32, TAU / np as f32);
        let mut sum = 0.0;
        for j in 0..nt {
            let th = (j as f32 + 0.5) * dt;
            let ft = f(th);
            if ft == 0.0 {
                continue;
            }
            let w = th.cos() * th.sin() * dt * dp;
            for i in 0..np {
                let ph = (i as f32 + 0.5) * dp;
                let d = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                sum += self.sky(d, lambda) * ft * w;
            }
        }
        sum
    }
}
