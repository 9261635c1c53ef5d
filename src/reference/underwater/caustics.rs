//! The caustics of the §4 reference by light tracing (the parent module's docs): sun rays
//! through the exact surface mesh to the objects and the floor, each hit's radiance averaged
//! over its pixel.
use glam::Vec3;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::Mutex;

use super::bvh::Bvh;
use super::Visible;
use crate::reference::light_trace::{trace_refracted_rows, RayGrid};
use crate::scene::geometry;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::surface::SurfaceMesh;
use crate::water_light::BandOptics;

/// The objects' and the floor's triangles (objects first; albedo −1 marks the floor's corners,
/// whose albedo is the floor's per band and pattern) and their BVH.
pub(super) struct Surfaces<'a> {
    pub(super) bvh: &'a Bvh,
    pub(super) mesh: &'a crate::scene::models::TriangleMesh,
    pub(super) albedo: &'a [f32],
}

/// What every traced ray's hit needs to find its pixel and add its light (the pixel's
/// irradiance and its radiance averaged over the pixel, module docs).
struct Deposit<'a> {
    scene: &'a Scene,
    bands: &'a [BandOptics],
    surfaces: &'a Surfaces<'a>,
    visible: &'a [Option<Visible>],
    frame: crate::scene::camera::CameraFrame,
    vp: glam::Mat4,
    /// Flux of one ray per band.
    flux: Vec<f32>,
    /// The image plane's pixel size (at unit distance for a perspective camera).
    pixel: (f32, f32),
}

impl Deposit<'_> {
    /// The ray from `o` along `d` carrying transmittance `t` per band: where it meets the
    /// objects or the floor seen by the eye, its irradiance into `acc` (when the pixel's centre
    /// sees a surface it lights) and its radiance averaged over the pixel into `rad`.
    fn ray(&self, o: Vec3, d: Vec3, t: &[f32], acc: &mut [f32], rad: &mut [f32]) {
        let (w, h) = (self.scene.image.width, self.scene.image.height);
        let nb = self.bands.len();
        let (cam, frame, bvh) = (&self.scene.camera, &self.frame, self.surfaces.bvh);
        let Some(hit) = bvh.intersect(o, d, 1e-5, f32::INFINITY) else {
            return;
        };
        let q = o + d * hit.t;
        let c = self.vp.project_point3(q);
        let (x, y) = ((c.x * 0.5 + 0.5) * w as f32, (0.5 - c.y * 0.5) * h as f32);
        if !(0.0..w as f32).contains(&x) || !(0.0..h as f32).contains(&y) || c.z.abs() > 1.0 {
            return;
        }
        let i = y as usize * w + x as usize;
        // Seen by the eye: nothing between the eye (orthographic: the image plane) and q.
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
        let mesh = self.surfaces.mesh;
        let tri = &mesh.indices[3 * hit.tri..3 * hit.tri + 3];
        let wts = [1.0 - hit.u - hit.v, hit.u, hit.v];
        let mut n = (0..3)
            .map(|k| mesh.normals[tri[k] as usize] * wts[k])
            .sum::<Vec3>()
            .normalize_or(Vec3::Z);
        if n.dot(to_eye) < 0.0 {
            n = -n;
        }
        let cos_view = n.dot(to_eye);
        if d.dot(n) >= 0.0 || cos_view <= 0.0 {
            return;
        }
        let a = self.surfaces.albedo[tri[0] as usize];
        let (dx, dy) = self.pixel;
        // The pixel's average radiance over the image plane, (1 / Δx Δy) ∫ L dx dy: a surface
        // element dA at distance l seen at cos θ covers dA cos θ |v|³ / l² of the unit-distance
        // image plane (v the unnormalised pixel direction, |v|³ = 1 / (d̂·f̂)³), or dA cos θ of
        // an orthographic one.
        let cover = if frame.orthographic {
            cos_view
        } else {
            let cos_f = (-to_eye).dot(frame.forward).max(1e-6);
            cos_view / (dist * dist * cos_f * cos_f * cos_f)
        } / (dx * dy);
        // Irradiance also on the surface the pixel's centre sees (module docs).
        let centre_lit = self.visible[i].as_ref().is_some_and(|v| d.dot(v.n) < 0.0);
        let pattern = if a >= 0.0 {
            1.0
        } else {
            geometry::floor_pattern(&self.scene.bottom, q.truncate())
        };
        for (b, band) in self.bands.iter().enumerate() {
            let e = self.flux[b] * t[b] * (-band.c * hit.t).exp();
            let rho = if a >= 0.0 { a } else { band.floor_albedo * pattern };
            // `dist` is also the orthographic view distance (from the image plane).
            rad[i * nb + b] += e * rho / std::f32::consts::PI * (-band.c * dist).exp() * cover;
            if centre_lit {
                acc[i * nb + b] += e;
            }
        }
    }
}

/// Strips of launch rows the light tracing is cut into (at most; fewer when the grid has fewer
/// rows): the most threads it keeps busy.
const STRIPS: usize = 16;

/// The light traced so far: the strips before `next` summed in order, the later ones that
/// are done waiting their turn.
struct Total {
    next: usize,
    pending: BTreeMap<usize, (Vec<f32>, Vec<f32>)>,
    irradiance: Vec<f32>,
    radiance: Vec<f32>,
}

impl Total {
    /// Strip `k`'s irradiance and radiance: added now if its turn, else kept until it is.
    fn add(&mut self, k: usize, irradiance: Vec<f32>, radiance: Vec<f32>) {
        self.pending.insert(k, (irradiance, radiance));
        while let Some((e, l)) = self.pending.remove(&self.next) {
            for (o, v) in self.irradiance.iter_mut().zip(&e) {
                *o += v;
            }
            for (o, v) in self.radiance.iter_mut().zip(&l) {
                *o += v;
            }
            self.next += 1;
        }
    }
}

/// The irradiance summed in each pixel divided by the pixel's footprint on the surface its
/// centre sees: t² Ω_px / |cos θ|, Ω_px = Δx Δy / |v|³ (Δx Δy for an orthographic camera).
fn per_footprint(out: &mut [f32], d: &Deposit) {
    let (w, h) = (d.scene.image.width, d.scene.image.height);
    let nb = d.bands.len();
    let (cam, frame) = (&d.scene.camera, &d.frame);
    let (dx, dy) = d.pixel;
    for (i, vis) in d.visible.iter().enumerate() {
        let Some(v) = vis else { continue };
        let (_, dir) = cam.ray((i % w) as f32, (i / w) as f32, w, h);
        let len = 1.0 / dir.dot(frame.forward); // |v| with v = forward + offset
        let area = if frame.orthographic {
            dx * dy / dir.dot(v.n).abs().max(1e-4)
        } else {
            v.t * v.t * dx * dy / (len * len * len) / dir.dot(v.n).abs().max(1e-4)
        };
        for b in 0..nb {
            out[i * nb + b] /= area;
        }
    }
}

/// Caustics by light tracing (see the module docs): (irradiance on the surface each pixel's
/// centre sees, radiance averaged over each pixel), spectral per pixel.
#[allow(clippy::too_many_arguments)]
pub(super) fn light_trace(
    scene: &Scene,
    bands: &[BandOptics],
    mesh: &SurfaceMesh,
    surfaces: &Surfaces,
    visible: &[Option<Visible>],
    n_path: f32,
    set: super::Settings,
    light: &Lighting,
    progress: bool,
) -> (Vec<f32>, Vec<f32>) {
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = bands.len();
    let aspect = w as f32 / h as f32;
    let frame = scene.camera.frame(aspect);
    let n_band: Vec<f32> = bands.iter().map(|b| b.n).collect();
    let grid = RayGrid::over_mesh(mesh, set.rays_per_m2, set.seed);
    let deposit = Deposit {
        scene,
        bands,
        surfaces,
        visible,
        vp: scene.camera.view_projection(aspect),
        flux: bands.iter().map(|b| grid.ray_flux(light.sun_dir, b.e_sun)).collect(),
        pixel: (2.0 * frame.half[0] / w as f32, 2.0 * frame.half[1] / h as f32),
        frame,
    };
    // Its cost is the mesh's area × rays_per_m2, whatever the image's size.
    let bar = crate::reference::progress_bar(progress, grid.ny, "light tracing", "rows of rays");
    // Fixed strips of launch rows, each traced into its own buffers and added to the total in
    // strip order (a strip waits in `pending` until those before it are in): the same bits on
    // any number of threads. Threads take the strips in order, so few wait at once.
    let strips = grid.ny.clamp(1, STRIPS);
    let per = grid.ny.div_ceil(strips);
    let total = Mutex::new(Total {
        next: 0,
        pending: BTreeMap::new(),
        irradiance: vec![0.0f32; w * h * nb],
        radiance: vec![0.0f32; w * h * nb],
    });
    (0..strips).par_bridge().for_each(|k| {
        let rows = (k * per).min(grid.ny)..((k + 1) * per).min(grid.ny);
        let mut acc = vec![0.0f32; w * h * nb];
        let mut rad = vec![0.0f32; w * h * nb];
        trace_refracted_rows(
            mesh,
            light.sun_dir,
            n_path,
            &n_band,
            &grid,
            rows,
            |o, d, t| deposit.ray(o, d, t, &mut acc, &mut rad),
            bar.as_deref(),
        );
        total.lock().unwrap_or_else(|e| e.into_inner()).add(k, acc, rad);
    });
    let Total {
        irradiance: mut out,
        radiance,
        ..
    } = total.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    per_footprint(&mut out, &deposit);
    (out, radiance)
}
