//! Reference for the foundation scene: per pixel, the camera ray is intersected exactly with
//! the surface mesh (`SurfaceMesh::intersect`: the same triangles and interpolated normals the
//! GPU rasterises), shaded with the sky evaluated analytically (no sky texture), the sun's
//! disc, Fresnel per band, and the refracted path to the bottom — the same model as
//! `glsl/above_water/shade.frag`, computed independently of GL.
use glam::Vec3;

use crate::above_water::physics::{glitter, path_index, BandOptics};
use crate::kit::spectral_to_image;
use crate::optics::interface::{fresnel_reflectance, reflect, refract};
use crate::scene::lighting::Lighting;
use crate::scene::{Bottom, BottomPattern, Scene};
use crate::surface::SurfaceMesh;

/// Spectral radiance per pixel (row 0 at the top, bands per pixel) and the sRGB image.
pub fn render(scene: &Scene, progress: bool) -> Result<(crate::output::Image, Vec<f32>), crate::Error> {
    let s = &scene.surface;
    let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
    let light = Lighting::new(scene);
    let bands = BandOptics::all(scene, &light);
    let n_path = path_index(&bands);
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = bands.len();
    let spectral = super::parallel_rows(w, h, nb, progress, |y, row| {
        for x in 0..w {
            let (o, d) = scene.camera.ray(x as f32, y as f32, w, h);
            shade(
                scene,
                &mesh,
                &light,
                &bands,
                n_path,
                o,
                d,
                &mut row[x * nb..(x + 1) * nb],
            );
        }
    });
    Ok((spectral_to_image(w, h, &scene.bands, &spectral), spectral))
}

/// The light reflected at the surface toward the eye in one band, for a camera ray `d` (unit)
/// meeting the surface where its shading normal is `n` (unit, facing the ray: d·n < 0):
/// Fresnel R(cos i) times the sky at the mirrored ray (its z made non-negative), plus either
/// the sun's disc seen in the mirror (`sigma2` = 0) or the glitter of sub-grid facets of slope
/// variance `sigma2` (> 0). Shared with `reference::sea_colour`.
pub fn reflected(light: &Lighting, band: &BandOptics, d: Vec3, n: Vec3, sigma2: f32) -> f32 {
    let fr = fresnel_reflectance(-d.dot(n), 1.0, band.n);
    let mut r = reflect(d, n);
    r.z = r.z.abs();
    let r = r.normalize();
    if sigma2 > 0.0 {
        fr * light.sky(r, band.lambda) + glitter(-d, n, light.sun_dir, sigma2, band.sun_irradiance, band.n)
    } else {
        fr * light.radiance(r, band.lambda)
    }
}

#[allow(clippy::too_many_arguments)]
fn shade(
    scene: &Scene,
    mesh: &SurfaceMesh,
    light: &Lighting,
    bands: &[BandOptics],
    n_path: f32,
    o: Vec3,
    d: Vec3,
    out: &mut [f32],
) {
    let Some(hit) = mesh.intersect(o, d, 0.0) else {
        for (v, b) in out.iter_mut().zip(bands) {
            *v = light.radiance(d, b.lambda);
        }
        return;
    };
    let mut n = hit.normal;
    if d.dot(n) > 0.0 {
        n = -n;
    }
    let cos_i = -d.dot(n);
    let bottom = match &scene.bottom {
        Bottom::Constant { depth, pattern, .. } => refract(d, n, 1.0 / n_path).filter(|t| t.z < 0.0).map(|t| {
            let s = (hit.position.z + depth) / -t.z;
            let q = hit.position + t * s;
            let f = match pattern {
                BottomPattern::Uniform => 1.0,
                p => p.factor(q.x, q.y),
            };
            (s, f)
        }),
        Bottom::Infinite | Bottom::Slope { .. } | Bottom::HeightMap { .. } => None,
    };
    let sigma2 = scene.surface.slope_variance;
    for (v, b) in out.iter_mut().zip(bands) {
        let fr = fresnel_reflectance(cos_i, 1.0, b.n);
        let mut l = reflected(light, b, d, n, sigma2);
        if let Some((s, f)) = bottom {
            l += (1.0 - fr) / (b.n * b.n) * b.bottom_radiance * f * (-b.c * s).exp();
        }
        *v = l;
    }
}
