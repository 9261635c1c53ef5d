//! The CPU ground truth for §4 (the viewpoint under water), sharing the light model of
//! `underwater::model` but none of the GPU's discretisations (no sub-volumes, tetrahedra,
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
//!   floor in one pixel) and grazing curves come out right; an earlier estimator, the pixel's
//!   flux over the footprint of the surface at its centre, was 20× off on single silhouette
//!   pixels (fig8a: 36% of the caustics' squared error from one pixel). The second output, the
//!   irradiance on the surface each pixel's centre sees, is still that one: the flux landing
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
//!   millimetres, which a fixed-step march hits or misses by chance (a view along the beams:
//!   13% relative RMSE between steps of 5 and 2.5 cm), are integrated like any other. Only
//!   depths above the deepest sample plane are lit, as on the GPU.
pub(crate) mod bvh;

use glam::{Vec2, Vec3};

use crate::illumination::{clamp_area, signed_area_xy, IlluminationVolumes};
use crate::output::Image;
use crate::reference::light_trace::{trace_refracted, RayGrid};
use crate::render::spectral_to_image;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::surface::SurfaceMesh;
use crate::underwater::model::{self, BandOptics, SceneGeometry};
use bvh::Bvh;

/// Sampling settings of the reference.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Light-tracing rays per square metre of the surface mesh.
    pub rays_per_m2: f32,
    /// The shafts' quadrature: panels of at most `step` / 2 metres on each exact chord (for
    /// e^{−c l}, β, the shadow rays; 1/A is integrated exactly per panel). The chords make the
    /// result all but independent of it (1e-5 between 0.05 and 0.0125 m along the beams).
    pub step: f32,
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

struct Visible {
    t: f32,
    p: Vec3,
    n: Vec3,
    albedo: Vec<f32>,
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
    let n_path = model::path_index(&bands);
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
    // Primary hits.
    let visible: Vec<Option<Visible>> = (0..w * h)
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
                        b.floor_albedo * model::floor_pattern(&scene.bottom, p.truncate())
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
        .collect();
    let surfaces = Surfaces {
        bvh: &scene_bvh,
        mesh: &all,
        albedo: &albedo,
    };
    let (irradiance, caustic_radiance) = if parts.caustics {
        light_trace(scene, &bands, &mesh, &surfaces, &visible, n_path, set, &light)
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

/// The objects' and the floor's triangles (objects first; albedo −1 marks the floor's corners,
/// whose albedo is the floor's per band and pattern) and their BVH.
struct Surfaces<'a> {
    bvh: &'a Bvh,
    mesh: &'a crate::scene::models::TriangleMesh,
    albedo: &'a [f32],
}

/// Caustics by light tracing (see the module docs): (irradiance on the surface each pixel's
/// centre sees, radiance averaged over each pixel), spectral per pixel.
#[allow(clippy::too_many_arguments)]
fn light_trace(
    scene: &Scene,
    bands: &[BandOptics],
    mesh: &SurfaceMesh,
    surfaces: &Surfaces,
    visible: &[Option<Visible>],
    n_path: f32,
    set: Settings,
    light: &Lighting,
) -> (Vec<f32>, Vec<f32>) {
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = bands.len();
    let cam = &scene.camera;
    let aspect = w as f32 / h as f32;
    let frame = cam.frame(aspect);
    let vp = cam.view_projection(aspect);
    let bvh = surfaces.bvh;
    let n_band: Vec<f32> = bands.iter().map(|b| b.n).collect();
    let grid = RayGrid::over_mesh(mesh, set.rays_per_m2, set.seed);
    let flux: Vec<f32> = bands.iter().map(|b| grid.ray_flux(light.sun_dir, b.e_sun)).collect();
    // The image plane's pixel size (at unit distance for a perspective camera).
    let (dx, dy) = (2.0 * frame.half[0] / w as f32, 2.0 * frame.half[1] / h as f32);
    // Split the strata rows among threads (each its own sub-grid and seed: still stratified).
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(grid.ny.max(1));
    let per = grid.ny.div_ceil(threads);
    let cell_y = (grid.max.y - grid.min.y) / grid.ny as f32;
    let parts: Vec<(Vec<f32>, Vec<f32>)> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let (j0, j1) = ((k * per).min(grid.ny), ((k + 1) * per).min(grid.ny));
                let sub = RayGrid {
                    min: Vec2::new(grid.min.x, grid.min.y + j0 as f32 * cell_y),
                    max: Vec2::new(grid.max.x, grid.min.y + j1 as f32 * cell_y),
                    nx: grid.nx,
                    ny: j1 - j0,
                    seed: set.seed.wrapping_add(k as u64 * 7919),
                };
                let (flux, n_band) = (&flux, &n_band);
                sc.spawn(move || {
                    let mut acc = vec![0.0f32; w * h * nb];
                    let mut rad = vec![0.0f32; w * h * nb];
                    if sub.ny == 0 {
                        return (acc, rad);
                    }
                    trace_refracted(mesh, light.sun_dir, n_path, n_band, &sub, |o, d, t| {
                        let Some(hit) = bvh.intersect(o, d, 1e-5, f32::INFINITY) else {
                            return;
                        };
                        let q = o + d * hit.t;
                        let c = vp.project_point3(q);
                        let (x, y) = ((c.x * 0.5 + 0.5) * w as f32, (0.5 - c.y * 0.5) * h as f32);
                        if !(0.0..w as f32).contains(&x) || !(0.0..h as f32).contains(&y) || c.z.abs() > 1.0 {
                            return;
                        }
                        let i = y as usize * w + x as usize;
                        // Seen by the eye: nothing between the eye (orthographic: the image plane)
                        // and q.
                        let from = if frame.orthographic {
                            q - frame.forward * frame.forward.dot(q - cam.position)
                        } else {
                            cam.position
                        };
                        let dist = (q - from).length();
                        let to_eye = (from - q) / dist;
                        let occluded = bvh.intersect(from, -to_eye, 0.0, dist * (1.0 - 1e-4) - 1e-4).is_some();
                        if occluded {
                            return;
                        }
                        // The hit's own shading normal toward the eye; lit from the eye's side.
                        let tri = &surfaces.mesh.indices[3 * hit.tri..3 * hit.tri + 3];
                        let wts = [1.0 - hit.u - hit.v, hit.u, hit.v];
                        let mut n = (0..3)
                            .map(|k| surfaces.mesh.normals[tri[k] as usize] * wts[k])
                            .sum::<Vec3>()
                            .normalize_or(Vec3::Z);
                        if n.dot(to_eye) < 0.0 {
                            n = -n;
                        }
                        let cos_view = n.dot(to_eye);
                        if d.dot(n) >= 0.0 || cos_view <= 0.0 {
                            return;
                        }
                        let a = surfaces.albedo[tri[0] as usize];
                        // The pixel's average radiance over the image plane, (1 / Δx Δy) ∫ L dx dy:
                        // a surface element dA at distance l seen at cos θ covers
                        // dA cos θ |v|³ / l² of the unit-distance image plane (v the unnormalised
                        // pixel direction, |v|³ = 1 / (d̂·f̂)³), or dA cos θ of an orthographic one.
                        let cover = if frame.orthographic {
                            cos_view
                        } else {
                            let cos_f = (-to_eye).dot(frame.forward).max(1e-6);
                            cos_view / (dist * dist * cos_f * cos_f * cos_f)
                        } / (dx * dy);
                        let centre = visible[i].as_ref();
                        for b in 0..nb {
                            let e = flux[b] * t[b] * (-bands[b].c * hit.t).exp();
                            let rho = if a >= 0.0 {
                                a
                            } else {
                                bands[b].floor_albedo * model::floor_pattern(&scene.bottom, q.truncate())
                            };
                            let view = if frame.orthographic {
                                (q - from).dot(frame.forward)
                            } else {
                                dist
                            };
                            rad[i * nb + b] += e * rho / std::f32::consts::PI * (-bands[b].c * view).exp() * cover;
                            // Irradiance on the surface the pixel's centre sees (module docs).
                            if let Some(v) = centre {
                                if d.dot(v.n) < 0.0 {
                                    acc[i * nb + b] += e;
                                }
                            }
                        }
                    });
                    (acc, rad)
                })
            })
            .collect();
        handles.into_iter().map(|hd| hd.join().unwrap_or_default()).collect()
    });
    let mut out = vec![0.0f32; w * h * nb];
    let mut radiance = vec![0.0f32; w * h * nb];
    for (p, r) in &parts {
        for (o, v) in out.iter_mut().zip(p) {
            *o += v;
        }
        for (o, v) in radiance.iter_mut().zip(r) {
            *o += v;
        }
    }
    // Footprint of each pixel on its surface: t² Ω_px / |cos θ|, Ω_px = Δx Δy / |v|³.
    for (i, vis) in visible.iter().enumerate() {
        let Some(v) = vis else { continue };
        let (_, d) = cam.ray((i % w) as f32, (i / w) as f32, w, h);
        let len = 1.0 / d.dot(frame.forward); // |v| with v = forward + offset
        let area = if frame.orthographic {
            dx * dy / d.dot(v.n).abs().max(1e-4)
        } else {
            v.t * v.t * dx * dy / (len * len * len) / d.dot(v.n).abs().max(1e-4)
        };
        for b in 0..nb {
            out[i * nb + b] /= area;
        }
    }
    (out, radiance)
}

/// The containment test: which illumination volumes hold a point, and their E_⊥ there.
struct VolumeFinder<'a> {
    vols: &'a IlluminationVolumes,
    mesh: &'a SurfaceMesh,
    mean: Vec3,
    radius: i64,
    deepest: f32,
    c: Vec<f32>,
}

impl<'a> VolumeFinder<'a> {
    fn new(vols: &'a IlluminationVolumes, mesh: &'a SurfaceMesh, c: Vec<f32>) -> VolumeFinder<'a> {
        let nv = mesh.positions.len();
        let mean = ((0..nv).map(|v| vols.ray_direction(v)).sum::<Vec3>()).normalize_or(Vec3::NEG_Z);
        let deepest = vols.planes().last().copied().unwrap_or(0.0);
        // The largest horizontal drift of a vertex ray from the mean ray at the deepest plane.
        let drift = (0..nv)
            .map(|v| {
                let p = mesh.positions[v];
                let (r, l) = (vols.ray_direction(v), (-deepest - p.z));
                ((r / -r.z - mean / -mean.z) * l).truncate().length()
            })
            .fold(0.0f32, f32::max);
        let cell = mesh.cell_size().min_element();
        VolumeFinder {
            vols,
            mesh,
            mean,
            radius: (drift / cell).ceil() as i64 + 1,
            deepest,
            c,
        }
    }

    /// Every volume containing `x`: `f(E_⊥ per band, interpolated ray direction)`.
    fn volumes_at(&self, x: Vec3, e: &mut [f32], mut f: impl FnMut(&[f32], Vec3)) {
        let depth = -x.z;
        if depth <= 0.0 || depth > self.deepest {
            return;
        }
        let m = self.mesh;
        let x0 = x.truncate() - (self.mean / -self.mean.z).truncate() * depth;
        let cs = m.cell_size();
        let ci = ((x0 - m.min) / cs).floor();
        let (ci, cj) = (ci.x as i64, ci.y as i64);
        for j in (cj - self.radius).max(0)..=(cj + self.radius).min(m.cells_y as i64 - 1) {
            for i in (ci - self.radius).max(0)..=(ci + self.radius).min(m.cells_x as i64 - 1) {
                for t in [
                    2 * (j as usize * m.cells_x + i as usize),
                    2 * (j as usize * m.cells_x + i as usize) + 1,
                ] {
                    e.iter_mut().for_each(|v| *v = 0.0);
                    if let Some(r) = self.add_volume(t, x, depth, e) {
                        f(e, r.normalize_or(self.mean));
                    }
                }
            }
        }
    }

    fn add_volume(&self, t: usize, x: Vec3, depth: f32, e: &mut [f32]) -> Option<Vec3> {
        let v = self.vols.volume_triangle(t).map(|i| i as usize);
        let (r, p): (Vec<Vec3>, Vec<Vec3>) = v
            .iter()
            .map(|&i| {
                let (p0, r) = (self.vols.level_position(i, 0), self.vols.ray_direction(i));
                (r, p0 + r * ((-depth - p0.z) / r.z))
            })
            .unzip();
        let a = signed_area_xy(p[0], p[1], p[2]);
        if a == 0.0 || !a.is_finite() {
            return None;
        }
        let lam = [(1, 2), (2, 0), (0, 1)].map(|(j, k)| signed_area_xy(x, p[j], p[k]) / a);
        if lam.iter().any(|&l| l < 0.0) {
            return None;
        }
        let area = clamp_area(a, self.vols.signed_area(t, 0));
        for (b, eb) in e.iter_mut().enumerate() {
            let flux = self.vols.flux(t, b);
            for c in 0..3 {
                // E_⊥ = Φ T_v e^{−c l_v} / A_h / |r_v.z| (illumination module docs).
                let l = ((-depth - self.vols.level_position(v[c], 0).z) / r[c].z).max(0.0);
                let tr = self.vols.transmittance(v[c], b);
                *eb += lam[c] * flux * tr * (-self.c[b] * l).exp() / area / r[c].z.abs();
            }
        }
        Some(lam[0] * r[0] + lam[1] * r[1] + lam[2] * r[2])
    }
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

impl VolumeFinder<'_> {
    /// Adds the shafts' radiance along the ray o + s d, s ∈ [0, t_max], to `px` (per band):
    /// Σ over the volumes the ray crosses of ∫ β(α) E_⊥ V e^{−c s} ds on the exact chords (module
    /// docs), with panels of length ≤ `step` / 2.
    #[allow(clippy::too_many_arguments)]
    fn shafts(&self, o: Vec3, d: Vec3, t_max: f32, step: f32, objects: &Bvh, bands: &[BandOptics], px: &mut [f32]) {
        // Lit: 0 < depth(s) = −(o.z + d.z s) ≤ deepest.
        let (lo, hi) = if d.z.abs() < 1e-9 {
            if -o.z > 0.0 && -o.z <= self.deepest {
                (0.0, t_max)
            } else {
                return;
            }
        } else {
            let (s_top, s_deep) = (-o.z / d.z, (-self.deepest - o.z) / d.z);
            (s_top.min(s_deep).max(0.0), s_top.max(s_deep).min(t_max))
        };
        if hi <= lo || hi.is_nan() || lo.is_nan() {
            return;
        }
        let m = self.mesh;
        let cs = m.cell_size();
        let slope = (self.mean / -self.mean.z).truncate();
        // The ray's trace on the surface grid along the mean ray, in cell units.
        let trace = |s: f32| {
            let x = o + d * s;
            (x.truncate() - slope * -x.z - m.min) / cs
        };
        let (a, b) = (trace(lo), trace(hi));
        let r = self.radius as f32 + 1.0;
        let (i0, i1) = (
            ((a.x.min(b.x) - r).floor() as i64).max(0),
            ((a.x.max(b.x) + r).ceil() as i64).min(m.cells_x as i64 - 1),
        );
        let (j0, j1) = (
            ((a.y.min(b.y) - r).floor() as i64).max(0),
            ((a.y.max(b.y) + r).ceil() as i64).min(m.cells_y as i64 - 1),
        );
        let ab = b - a;
        let len2 = ab.length_squared();
        for j in j0..=j1 {
            for i in i0..=i1 {
                let c = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let f = if len2 > 0.0 {
                    ((c - a).dot(ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                if (a + ab * f - c).length() > r + 1.0 {
                    continue;
                }
                let cell = j as usize * m.cells_x + i as usize;
                for t in [2 * cell, 2 * cell + 1] {
                    self.chord_integral(t, o, d, (lo, hi), step, objects, bands, px);
                }
            }
        }
    }

    /// The shafts' radiance from volume `t` along the ray's chords in it within `range`.
    #[allow(clippy::too_many_arguments)]
    fn chord_integral(
        &self,
        t: usize,
        o: Vec3,
        d: Vec3,
        range: (f32, f32),
        step: f32,
        objects: &Bvh,
        bands: &[BandOptics],
        px: &mut [f32],
    ) {
        let nb = bands.len();
        if (0..nb).all(|b| self.vols.flux(t, b) <= 0.0) {
            return;
        }
        let v = self.vols.volume_triangle(t).map(|i| i as usize);
        // Corner c at the ray's depth: p0 + r (δ(s) + p0.z) / −r.z with δ(s) = −(o.z + d.z s);
        // relative to x(s): u_c + w_c s (xy), in f64 (the quadratics' roots).
        let (mut u, mut w) = ([[0.0f64; 2]; 3], [[0.0f64; 2]; 3]);
        for c in 0..3 {
            let (p0, r) = (self.vols.level_position(v[c], 0), self.vols.ray_direction(v[c]));
            let k = -r / r.z; // d(corner)/d(depth), xy
                              // corner(s) = p0.xy + k.xy (δ(s) + p0.z) = p0.xy + k.xy (p0.z − o.z) − k.xy d.z s.
            let base = p0.truncate() + k.truncate() * (p0.z - o.z) - o.truncate();
            let rate = -k.truncate() * d.z - d.truncate();
            u[c] = [base.x as f64, base.y as f64];
            w[c] = [rate.x as f64, rate.y as f64];
        }
        let cross = |p: [f64; 2], q: [f64; 2]| p[0] * q[1] - p[1] * q[0];
        // N_c(s) = ½ q_j × q_k, q = u + w s: coefficients (constant, linear, quadratic).
        let quad: [[f64; 3]; 3] = [(1, 2), (2, 0), (0, 1)].map(|(j, k)| {
            [
                0.5 * cross(u[j], u[k]),
                0.5 * (cross(u[j], w[k]) + cross(w[j], u[k])),
                0.5 * cross(w[j], w[k]),
            ]
        });
        let eval = |q: &[f64; 3], s: f64| q[0] + s * (q[1] + s * q[2]);
        let (lo, hi) = (range.0 as f64, range.1 as f64);
        let mut cuts = vec![lo, hi];
        for q in &quad {
            for root in quadratic_roots(q[2], q[1], q[0]) {
                if root > lo && root < hi {
                    cuts.push(root);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let inside = |s: f64| {
            let n = quad.map(|q| eval(&q, s));
            n.iter().all(|&x| x >= 0.0) || n.iter().all(|&x| x <= 0.0)
        };
        let top = self.vols.signed_area(t, 0);
        let a_min = clamp_area(0.0, top) as f64;
        let area = |s: f64| quad.iter().map(|q| eval(q, s)).sum::<f64>();
        let rz = v.map(|i| self.vols.ray_direction(i).z.abs());
        let dirs = v.map(|i| self.vols.ray_direction(i));
        let p0z = v.map(|i| self.vols.level_position(i, 0).z);
        for span in cuts.windows(2) {
            let (s0, s1) = (span[0], span[1]);
            if s1 - s0 <= 0.0 || !inside(0.5 * (s0 + s1)) {
                continue;
            }
            let panels = ((s1 - s0) / (0.5 * step as f64)).ceil().max(1.0) as usize;
            let h = (s1 - s0) / panels as f64;
            for k in 0..panels {
                let (pa, pb) = (s0 + k as f64 * h, s0 + (k + 1) as f64 * h);
                let sm = 0.5 * (pa + pb);
                // ∫ ds / max(|A|, A_min) over the panel, A linear between its ends.
                let inv_area = h * integral_inv_clamped_linear(area(pa), area(pb), a_min);
                let a_mid = area(sm);
                if a_mid == 0.0 || !a_mid.is_finite() {
                    continue;
                }
                let lam = quad.map(|q| (eval(&q, sm) / a_mid).clamp(0.0, 1.0) as f32);
                let x = o + d * sm as f32;
                let dir = (lam[0] * dirs[0] + lam[1] * dirs[1] + lam[2] * dirs[2]).normalize_or(self.mean);
                if objects.intersect(x, -dir, 1e-4, -x.z / -dir.z).is_some() {
                    continue;
                }
                let cos_a = dir.dot(-d);
                let depth = -x.z;
                for (b, pxb) in px.iter_mut().enumerate() {
                    let flux = self.vols.flux(t, b);
                    let mut e = 0.0;
                    for c in 0..3 {
                        let l = ((-depth - p0z[c]) / dirs[c].z).max(0.0);
                        let tr = self.vols.transmittance(v[c], b);
                        e += lam[c] * flux * tr * (-self.c[b] * l).exp() / rz[c];
                    }
                    let band = &bands[b];
                    *pxb += band.iop.vsf(cos_a) * e * inv_area as f32 * (-band.c * sm as f32).exp();
                }
            }
        }
    }
}

/// Real roots of a x² + b x + c (a, b or both may vanish).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return Vec::new();
    }
    if a.abs() <= 1e-12 * scale {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    // The stable form: q = −(b + sign(b) √disc)/2, roots q/a and c/q.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut r = vec![q / a];
    if q != 0.0 {
        r.push(c / q);
    }
    r
}

/// ∫₀¹ du / max(|a(u)|, m) for a(u) = a0 + (a1 − a0) u, exactly.
fn integral_inv_clamped_linear(a0: f64, a1: f64, m: f64) -> f64 {
    let da = a1 - a0;
    let mut cuts = [0.0, 1.0, 0.0, 0.0, 0.0];
    let mut n = 2;
    if da != 0.0 {
        for v in [-m, 0.0, m] {
            let u = (v - a0) / da;
            if u > 0.0 && u < 1.0 {
                cuts[n] = u;
                n += 1;
            }
        }
    }
    let cuts = &mut cuts[..n];
    cuts.sort_by(f64::total_cmp);
    let a = |u: f64| a0 + da * u;
    let mut sum = 0.0;
    for w in cuts.windows(2) {
        let (u0, u1) = (w[0], w[1]);
        let len = u1 - u0;
        if len <= 0.0 {
            continue;
        }
        let (b0, b1) = (a(u0).abs(), a(u1).abs());
        if a(0.5 * (u0 + u1)).abs() < m {
            sum += len / m;
        } else if (b1 - b0).abs() <= 1e-9 * b0.max(b1) {
            sum += len / b0.max(m);
        } else {
            // |a| is linear from b0 to b1 on the piece (no sign change inside).
            sum += len * (b1 / b0).ln() / (b1 - b0);
        }
    }
    sum
}
