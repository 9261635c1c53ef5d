//! Shading of one viewing ray for the §5 reference (see the parent module's docs): objects
//! above the water, the surface with its reflected and refracted rays.
use glam::Vec3;

use super::geometry::{floor_albedo, ObjectHit};
use super::{Below, Context, Estimates, PixelKind, Seen};
use crate::above_water::physics::glitter;
use crate::optics::interface::reflect;

impl Context<'_> {
    /// Radiance of an object point above the water into `l`, its E_refl into `er`.
    pub(super) fn above(&self, est: &Estimates, h: &ObjectHit, l: &mut [f32], er: &mut [f32]) {
        let s = self.light.sun_dir;
        let lit = h.ng.dot(s) > 0.0 && !self.objects.blocks(h.p + h.ng * 1e-4, s, 0.0, f32::INFINITY);
        let cos = if lit { h.ns.dot(s).max(0.0) } else { 0.0 };
        est.reflected.irradiance(h.p, h.ng, er);
        for (b, band) in self.bands.iter().enumerate() {
            l[b] = band.above_water(h.albedo, band.under.e_sun * cos, er[b]);
        }
    }

    /// Shades one viewing ray: radiance into `l`, E_c into `e`, E_refl into `er`.
    pub(super) fn shade(
        &self,
        est: &Estimates,
        o: Vec3,
        d: Vec3,
        l: &mut [f32],
        e: &mut [f32],
        er: &mut [f32],
    ) -> PixelKind {
        e.fill(0.0);
        er.fill(0.0);
        let (hit, n, below) = match self.look(o, d) {
            Seen::Sky => {
                for (v, b) in l.iter_mut().zip(&self.bands) {
                    *v = self.light.radiance(d, b.under.lambda);
                }
                return PixelKind::Sky;
            }
            Seen::Above(h) => {
                self.above(est, &h, l, er);
                return PixelKind::ObjectAbove;
            }
            Seen::Surface { hit, n, below } => (hit, n, below),
        };
        let nb = self.bands.len();
        // L_water: the refracted ray's.
        let mut water = vec![0.0; nb];
        let kind = match below {
            Below::Object(h) => {
                est.under.irradiance(h.p, h.ng, e);
                for (b, band) in self.bands.iter().enumerate() {
                    water[b] = band.through_water(band.under_water(h.albedo, e[b], h.p.z), h.t);
                }
                PixelKind::ObjectBelow
            }
            Below::Floor { p, l: len } => {
                est.bins.irradiance(p.truncate(), e);
                for (b, band) in self.bands.iter().enumerate() {
                    let rho = floor_albedo(self.scene, band.under.floor_albedo, p.truncate());
                    water[b] = band.through_water(band.under_water(rho, e[b], p.z), len);
                }
                PixelKind::Floor
            }
            Below::Deep => {
                for (w, band) in water.iter_mut().zip(&self.bands) {
                    *w = band.water_colour;
                }
                PixelKind::Deep
            }
        };
        // L_reflected (before Fresnel): an object above the water, else the sky.
        let mut r = reflect(d, n);
        r.z = r.z.abs();
        let r = r.normalize();
        let sigma2 = self.scene.surface.slope_variance;
        let mut refl = vec![0.0; nb];
        if let Some(h) = self.objects.hit(hit.position, r, 1e-4, f32::INFINITY) {
            let mut scratch = vec![0.0; nb];
            self.above(est, &h, &mut refl, &mut scratch);
        } else {
            for (v, b) in refl.iter_mut().zip(&self.bands) {
                let lambda = b.under.lambda;
                *v = if sigma2 > 0.0 {
                    self.light.sky(r, lambda)
                } else {
                    self.light.radiance(r, lambda)
                };
            }
        }
        let cos_i = -d.dot(n);
        for (b, band) in self.bands.iter().enumerate() {
            l[b] = band.at_surface(cos_i, refl[b], water[b]);
            if sigma2 > 0.0 {
                l[b] += glitter(-d, n, self.light.sun_dir, sigma2, band.under.e_sun, band.under.n);
            }
        }
        kind
    }
}
