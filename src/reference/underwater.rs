//! The CPU ground truth for §4 (the viewpoint under water), sharing the light model of
//! `underwater::model` but none of the GPU's discretisations (no sub-volumes, tetrahedra,
//! stencil, shadow map or rasterisation):
//!
//! - **Caustics** by light tracing: sun rays through the exact surface mesh
//!   ([`super::light_trace::trace_refracted`]: refraction, Fresnel), attenuated by e^{−c l} to
//!   their first hit with the objects' and the floor's triangles (a BVH, exact ray–triangle
//!   intersection; shadows are implicit: a ray stops at the first surface). Each hit that the
//!   eye sees (its distance along its pixel's ray matches the pixel's primary hit) and that is
//!   lit from the eye's side adds its flux to that pixel; the pixel's irradiance is the flux
//!   over the pixel's footprint on the surface, A = t² Ω_px / |cos θ_view| (Ω_px the pixel's
//!   solid angle). Noise: about 1/√(rays per footprint).
//! - **Shafts** by ray marching each viewing ray (midpoint rule, step `step`) up to its first
//!   hit or the surface: at each point X the beam irradiance E_⊥ is found by the illumination
//!   volumes' containment test at X's exact depth (the cross-section of each candidate volume at
//!   that depth, barycentric interpolation of Φ T_v e^{−c l_v} / A_h / |r_v.z| — the same
//!   flux-conserving irradiance, evaluated exactly rather than between sample planes), the
//!   visibility by a shadow ray along −r to the surface against the objects, and
//!   L += β(α) E_⊥ V e^{−c s} Δs. Only depths above the deepest sample plane are lit, as on the
//!   GPU.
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
    /// Ray-marching step for the shafts, metres.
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
    let tri = |m: &crate::scene::models::TriangleMesh| -> Vec<[Vec3; 3]> {
        m.indices
            .chunks_exact(3)
            .map(|c| [0, 1, 2].map(|k| m.positions[c[k] as usize]))
            .collect()
    };
    let scene_bvh = Bvh::new(tri(&all));
    let object_bvh = Bvh::new(tri(&geo.objects));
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
    let irradiance = if parts.caustics {
        light_trace(scene, &bands, &mesh, &scene_bvh, &visible, n_path, set, &light)
    } else {
        vec![0.0; w * h * nb]
    };
    let finder = VolumeFinder::new(&vols, &mesh, bands.iter().map(|b| b.c).collect());
    let row = |y: usize, out: &mut [f32]| {
        for x in 0..w {
            let i = y * w + x;
            let (o, d) = cam.ray(x as f32, y as f32, w, h);
            let px = &mut out[x * nb..(x + 1) * nb];
            let (t_end, base): (f32, Vec<f32>) = match &visible[i] {
                Some(v) => {
                    let e =
                        (0..nb).map(|b| irradiance[i * nb + b] + bands[b].ambient(v.p.z) * parts.ambient as i32 as f32);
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
                px[b] = base[b] * att + wc * (1.0 - att);
            }
            if parts.shafts {
                let t_max = t_end.min(cam.far);
                let steps = (t_max / set.step).ceil().max(1.0) as usize;
                let ds = t_max / steps as f32;
                let mut e = vec![0.0; nb];
                for k in 0..steps {
                    let s = (k as f32 + 0.5) * ds;
                    let xq = o + d * s;
                    let Some(r) = finder.e_perp(xq, &mut e) else { continue };
                    let shadow = object_bvh.intersect(xq, -r, 1e-4, -xq.z / -r.z).is_some();
                    if shadow {
                        continue;
                    }
                    let cos_a = r.dot(-d);
                    for b in 0..nb {
                        px[b] += bands[b].iop.vsf(cos_a) * e[b] * (-bands[b].c * s).exp() * ds;
                    }
                }
            }
        }
    };
    let spectral = crate::reference::parallel_rows(w, h, nb, progress, row);
    Ok((spectral, irradiance))
}

/// Caustic irradiance on the visible surfaces by light tracing (see the module docs).
#[allow(clippy::too_many_arguments)]
fn light_trace(
    scene: &Scene,
    bands: &[BandOptics],
    mesh: &SurfaceMesh,
    bvh: &Bvh,
    visible: &[Option<Visible>],
    n_path: f32,
    set: Settings,
    light: &Lighting,
) -> Vec<f32> {
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = bands.len();
    let cam = &scene.camera;
    let aspect = w as f32 / h as f32;
    let frame = cam.frame(aspect);
    let vp = cam.view_projection(aspect);
    let n_band: Vec<f32> = bands.iter().map(|b| b.n).collect();
    let grid = RayGrid::over_mesh(mesh, set.rays_per_m2, set.seed);
    let flux: Vec<f32> = bands.iter().map(|b| grid.ray_flux(light.sun_dir, b.e_sun)).collect();
    // Split the strata rows among threads (each its own sub-grid and seed: still stratified).
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(grid.ny.max(1));
    let per = grid.ny.div_ceil(threads);
    let cell_y = (grid.max.y - grid.min.y) / grid.ny as f32;
    let parts: Vec<Vec<f32>> = std::thread::scope(|sc| {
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
                    if sub.ny == 0 {
                        return acc;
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
                        let Some(v) = &visible[i] else { return };
                        // Seen by the eye: nothing between the eye (orthographic: the image plane)
                        // and q, and lit from the side the eye sees.
                        let from = if frame.orthographic {
                            q - frame.forward * frame.forward.dot(q - cam.position)
                        } else {
                            cam.position
                        };
                        let dist = (q - from).length();
                        let occluded = bvh
                            .intersect(from, (q - from) / dist, 0.0, dist * (1.0 - 1e-4) - 1e-4)
                            .is_some();
                        if occluded || d.dot(v.n) >= 0.0 {
                            return;
                        }
                        for b in 0..nb {
                            acc[i * nb + b] += flux[b] * t[b] * (-bands[b].c * hit.t).exp();
                        }
                    });
                    acc
                })
            })
            .collect();
        handles.into_iter().map(|hd| hd.join().unwrap_or_default()).collect()
    });
    let mut out = vec![0.0f32; w * h * nb];
    for p in &parts {
        for (o, v) in out.iter_mut().zip(p) {
            *o += v;
        }
    }
    // Footprint of each pixel on its surface: t² Ω_px / |cos θ|, Ω_px = Δx Δy / |v|³.
    let (dx, dy) = (2.0 * frame.half[0] / w as f32, 2.0 * frame.half[1] / h as f32);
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
    out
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

    /// Σ over the volumes containing `x` of their interpolated E_⊥ (into `e`, per band);
    /// returns the mean ray direction there, None when no volume holds `x`.
    fn e_perp(&self, x: Vec3, e: &mut [f32]) -> Option<Vec3> {
        let depth = -x.z;
        if depth <= 0.0 || depth > self.deepest {
            return None;
        }
        let m = self.mesh;
        let x0 = x.truncate() - (self.mean / -self.mean.z).truncate() * depth;
        let cs = m.cell_size();
        let ci = ((x0 - m.min) / cs).floor();
        let (ci, cj) = (ci.x as i64, ci.y as i64);
        e.iter_mut().for_each(|v| *v = 0.0);
        let mut dir = Vec3::ZERO;
        let mut found = false;
        for j in (cj - self.radius).max(0)..=(cj + self.radius).min(m.cells_y as i64 - 1) {
            for i in (ci - self.radius).max(0)..=(ci + self.radius).min(m.cells_x as i64 - 1) {
                for t in [
                    2 * (j as usize * m.cells_x + i as usize),
                    2 * (j as usize * m.cells_x + i as usize) + 1,
                ] {
                    if let Some(r) = self.add_volume(t, x, depth, e) {
                        dir += r;
                        found = true;
                    }
                }
            }
        }
        found.then(|| dir.normalize_or(self.mean))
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
