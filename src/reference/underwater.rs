//! The CPU ground truth for §4 (the viewpoint under water), sharing the light model of
//! `water_light` and `scene::geometry` but none of the GPU's discretisations (no sub-volumes, tetrahedra,
//! stencil, shadow map or rasterisation):
//!
//! - **Caustics** by light tracing: sun rays through the exact surface mesh
//!   ([`super::light_trace::trace_refracted`]: refraction, Fresnel), attenuated by e^{−c l} to
//!   their first hit with the objects' and the floor's triangles (a BVH, exact ray–triangle
//!   intersection; shadows are implicit: a ray stops at the first surface). A hit q that the
//!   eye sees (nothing between the eye and q) on the side the eye sees (its own shading normal
//!   n, turned toward the eye) adds to its pixel the pixel-averaged radiance it carries: the
//!   image is (1 / Δx Δy) ∫ L dx dy over each pixel of the image plane (at unit distance; the
//!   GPU's caustics box-filtered from many samples a pixel are the same average), and a
//!   surface element dA at distance l, seen at cos θ = n · ω_eye, covers dA cos θ / (l² (ω̂ ·
//!   f̂)³) of that plane (ω̂ the direction from the eye, f̂ the forward axis; dA cos θ for an
//!   orthographic camera), so each ray adds Φ T e^{−c l_in} (ρ(q)/π) e^{−c l} cos θ /
//!   (l² (ω̂·f̂)³ Δx Δy) with q's own albedo, distance and normal. Silhouette pixels (teapot and
//!   floor in one pixel) and grazing curves come out right (the pixel's flux over the footprint
//!   of the surface at its centre is not, on silhouette pixels). The second output, the
//!   irradiance on the surface each pixel's centre sees, is that footprint estimate: the flux landing
//!   in the pixel over its footprint A = t² Ω_px / |cos θ_view| (Ω_px the pixel's solid
//!   angle). Noise: about 1/√(rays per footprint).
//! - **Shafts** by integrating along each viewing ray, up to its first hit or the surface, the
//!   illumination volumes' exact beam irradiance (no sample planes): in volume t at depth δ,
//!   E_⊥ = Σ_v λ_v Φ T_v e^{−c l_v} / |r_v.z| / max(|A(δ)|, A_min) — barycentric weights λ_v in
//!   the cross-section at δ, whose corners move linearly with δ, and its area A(δ) (the same
//!   flux-conserving irradiance as `illumination`, evaluated exactly rather than between sample
//!   planes). **Exact chords**: along the ray x(s) = o + s d the corners and x are all linear in
//!   s, so each λ_v's numerator (a signed area) is a quadratic in s and the chord of the ray in
//!   the volume is found exactly from their roots (all of one sign: inside). On each chord,
//!   panels of length ≤ `step`/2: 1/max(|A|, A_min) integrated exactly with A linear over the
//!   panel (the focus's 1/|A| peak is integrable, a point sample of it is not), the rest (λ_v,
//!   e^{−c l_v}, β(α) with the volume's interpolated ray direction, e^{−c s}, and the
//!   visibility by a shadow ray along −r to the surface against the objects) at the panel's
//!   midpoint: L += Σ_chords ∫ β(α) E_⊥ V e^{−c s} ds. Volumes narrowed by a focus to a few
//!   millimetres, which a fixed-step march hits or misses by chance, are integrated like any
//!   other. Only
//!   depths above the deepest sample plane are lit, as on the GPU.
pub(crate) mod bvh;
mod caustics;
mod volumes;

use glam::Vec3;

use crate::kit::spectral_to_image;
use crate::output::Image;
use crate::scene::geometry::{self, SceneGeometry};
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::water_light::{path_index, BandOptics};
use bvh::Bvh;
use caustics::{light_trace, Surfaces};
use volumes::VolumeFinder;

/// Sampling settings of the reference.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Light-tracing rays per square metre of the surface mesh.
    pub rays_per_m2: f32,
    /// The shafts' quadrature: panels of at most `step` / 2 metres on each exact chord (for
    /// e^{−c l}, β, the shadow rays; 1/A is integrated exactly per panel). The chords make the
    /// result all but independent of it.
    pub step: f32,
    /// Seed of the light-tracing rays' jitter.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            rays_per_m2: 40_000.0,
            step: 0.05,
            seed: 1,
        }
    }
}

/// Renders `scene` with the default settings: (image, spectral per pixel, row 0 at the top).
pub fn render(scene: &Scene, progress: bool) -> Result<(Image, Vec<f32>), crate::Error> {
    let (s, _) = render_with(scene, Settings::default(), progress, crate::underwater::Parts::ALL)?;
    Ok((
        spectral_to_image(scene.image.width, scene.image.height, &scene.bands, &s),
        s,
    ))
}

/// What a pixel's centre sees: distance, point, shading normal toward the eye, albedo per band.
struct Visible {
    t: f32,
    p: Vec3,
    n: Vec3,
    albedo: Vec<f32>,
}

/// Each pixel's primary hit on the objects or the floor (`all`, objects first; `albedo` −1
/// marks the floor's corners), None where the ray meets neither before the far plane.
fn primary_hits(
    scene: &Scene,
    bands: &[BandOptics],
    scene_bvh: &Bvh,
    all: &crate::scene::models::TriangleMesh,
    albedo: &[f32],
) -> Vec<Option<Visible>> {
    let (w, h) = (scene.image.width, scene.image.height);
    let cam = &scene.camera;
    (0..w * h)
        .map(|i| {
            let (o, d) = cam.ray((i % w) as f32, (i / w) as f32, w, h);
            let hit = scene_bvh.intersect(o, d, 0.0, cam.far)?;
            let c = &all.indices[3 * hit.tri..3 * hit.tri + 3];
            let wts = [1.0 - hit.u - hit.v, hit.u, hit.v];
            let lerp = |f: &dyn Fn(usize) -> Vec3| (0..3).map(|k| f(c[k] as usize) * wts[k]).sum::<Vec3>();
            let p = o + d * hit.t;
            let mut n = lerp(&|v| all.normals[v]).normalize_or(Vec3::Z);
            if n.dot(d) > 0.0 {
                n = -n;
            }
            let a = albedo[c[0] as usize];
            let rho = bands
                .iter()
                .map(|b| {
                    if a >= 0.0 {
                        a
                    } else {
                        b.floor_albedo * geometry::floor_pattern(&scene.bottom, p.truncate())
                    }
                })
                .collect();
            Some(Visible {
                t: hit.t,
                p,
                n,
                albedo: rho,
            })
        })
        .collect()
}

/// The reference with explicit settings and parts; returns (spectral radiance, caustic
/// irradiance on the visible surfaces), both spectral per pixel, row 0 at the top.
pub fn render_with(
    scene: &Scene,
    set: Settings,
    progress: bool,
    parts: crate::underwater::Parts,
) -> Result<(Vec<f32>, Vec<f32>), crate::Error> {
    let (w, h) = (scene.image.width, scene.image.height);
    let light = Lighting::new(scene);
    let bands = BandOptics::all(scene, &light);
    let nb = bands.len();
    let n_path = path_index(&bands);
    let (mesh, vols) = crate::underwater::volumes(scene, &bands, &light)?;
    let geo = SceneGeometry::build(scene)?;
    // Triangles: objects first, then the floor; per corner normal and albedo (−1: floor).
    let mut all = geo.objects.clone();
    let mut albedo = geo.object_albedo.clone();
    if let Some(f) = &geo.floor {
        albedo.extend(std::iter::repeat_n(-1.0, f.positions.len()));
        all.append(f);
    }
    let scene_bvh = Bvh::new(all.triangles().collect());
    let object_bvh = Bvh::new(geo.objects.triangles().collect());
    let cam = &scene.camera;
    let visible = primary_hits(scene, &bands, &scene_bvh, &all, &albedo);
    let surfaces = Surfaces {
        bvh: &scene_bvh,
        mesh: &all,
        albedo: &albedo,
    };
    let (irradiance, caustic_radiance) = if parts.caustics {
        light_trace(scene, &bands, &mesh, &surfaces, &visible, n_path, set, &light, progress)
    } else {
        (vec![0.0; w * h * nb], vec![0.0; w * h * nb])
    };
    let finder = VolumeFinder::new(&vols, &mesh, bands.iter().map(|b| b.c).collect());
    let row = |y: usize, out: &mut [f32]| {
        for x in 0..w {
            let i = y * w + x;
            let (o, d) = cam.ray(x as f32, y as f32, w, h);
            let px = &mut out[x * nb..(x + 1) * nb];
            let (t_end, base): (f32, Vec<f32>) = match &visible[i] {
                Some(v) => {
                    // The caustics come as pixel-averaged radiance (added below), the ambient
                    // light at the pixel's centre.
                    let e = (0..nb).map(|b| bands[b].ambient(v.p.z) * parts.ambient as i32 as f32);
                    let l = e.zip(&v.albedo).map(|(e, a)| a / std::f32::consts::PI * e).collect();
                    (v.t, l)
                }
                None => match mesh.intersect(o, d, 0.0) {
                    Some(s) if parts.ambient => {
                        let l = bands
                            .iter()
                            .map(|b| {
                                let wc = b.water_colour(cam.position.z);
                                b.from_below(d, s.normal, n_path, wc, |dir| light.radiance(dir, b.lambda))
                            })
                            .collect();
                        (s.t, l)
                    }
                    Some(s) => (s.t, vec![0.0; nb]),
                    None => (f32::INFINITY, vec![0.0; nb]),
                },
            };
            for b in 0..nb {
                let wc = bands[b].water_colour(cam.position.z) * parts.ambient as i32 as f32;
                let att = if t_end.is_finite() {
                    (-bands[b].c * t_end).exp()
                } else {
                    0.0
                };
                px[b] = base[b] * att + wc * (1.0 - att) + caustic_radiance[i * nb + b];
            }
            if parts.shafts {
                finder.shafts(o, d, t_end.min(cam.far), set.step, &object_bvh, &bands, px);
            }
        }
    };
    let spectral = crate::reference::parallel_rows(w, h, nb, progress, row);
    Ok((spectral, irradiance))
}

/// The caustic irradiance of the illumination-volume model itself at each pixel's primary hit
/// P (spectral per pixel, row 0 at the top): Σ over the volumes containing P of
/// E_⊥(P) max(0, −r·n) V(P), E_⊥ evaluated exactly at P's depth (no sample planes), V by a
/// shadow ray along −r against the objects — what the GPU's stencil method approximates, point
/// sampled at the pixel centre as the GPU samples it. Against the GPU it isolates the stencil
/// method's own error (E carried from a sub-volume's faces to P, the shadow map) from the volume
/// model's (against light tracing on a plane: [`super::light_trace::caustics_on_plane`]) and
/// from the pixel footprint (the light-traced reference averages over it).
pub fn volume_caustics(scene: &Scene) -> Result<Vec<f32>, crate::Error> {
    let (w, h) = (scene.image.width, scene.image.height);
    let light = Lighting::new(scene);
    let bands = BandOptics::all(scene, &light);
    let nb = bands.len();
    let (mesh, vols) = crate::underwater::volumes(scene, &bands, &light)?;
    let geo = SceneGeometry::build(scene)?;
    let mut all = geo.objects.clone();
    if let Some(f) = &geo.floor {
        all.append(f);
    }
    let scene_bvh = Bvh::new(all.triangles().collect());
    let object_bvh = Bvh::new(geo.objects.triangles().collect());
    let finder = VolumeFinder::new(&vols, &mesh, bands.iter().map(|b| b.c).collect());
    let cam = &scene.camera;
    let row = |y: usize, out: &mut [f32]| {
        let mut e = vec![0.0; nb];
        for x in 0..w {
            let (o, d) = cam.ray(x as f32, y as f32, w, h);
            let Some(hit) = scene_bvh.intersect(o, d, 0.0, cam.far) else {
                continue;
            };
            let c = &all.indices[3 * hit.tri..3 * hit.tri + 3];
            let wts = [1.0 - hit.u - hit.v, hit.u, hit.v];
            let mut n = (0..3)
                .map(|k| all.normals[c[k] as usize] * wts[k])
                .sum::<Vec3>()
                .normalize_or(Vec3::Z);
            if n.dot(d) > 0.0 {
                n = -n;
            }
            let p = o + d * hit.t;
            let px = &mut out[x * nb..(x + 1) * nb];
            finder.volumes_at(p, &mut e, |e, r| {
                let cos = (-r).dot(n);
                if cos <= 0.0 || object_bvh.intersect(p, -r, 1e-3, -p.z / -r.z).is_some() {
                    return;
                }
                for (o, e) in px.iter_mut().zip(e) {
                    *o += e * cos;
                }
            });
        }
    };
    Ok(crate::reference::parallel_rows(w, h, nb, false, row))
}
