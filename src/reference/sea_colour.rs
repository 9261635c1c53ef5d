//! CPU ground truth for §3, the colour of the sea with second-order scattering (thesis §3;
//! Iwasaki, Dobashi & Nishita, Volume Graphics 2003), for the same scene model as the GPU
//! method — `crate::sea_colour::model` — computed without any of its discretisations (no sample
//! planes, no scattering maps, no (θ, φ) grid about the sun, no distance tables).
//!
//! **Per pixel.** The camera ray (`Camera::ray`) is intersected exactly with the surface mesh
//! (`SurfaceMesh::intersect`); a miss sees `Lighting::radiance` (sky and sun disc). At a hit
//! with interpolated normal n (facing the ray):
//! 1. *reflected*: `above_water::reflected` — Fresnel R per band times the sky at the mirrored
//!    ray, plus the sun's disc (mirror) or its glitter (`slope_variance` > 0);
//! 2. the refracted ray t = refract(d, n, 1/n_path), n_path the band-mean index
//!    (`above_water::physics::path_index`); water radiance L_w leaves as T_b L_w / n_b²,
//!    T_b = 1 − R(cos i; 1, n_b);
//! 3. in homogeneous water (per band c and β from `WaterModel::iop`), depth max(0, −z) under
//!    the mean surface, lit by the parallel beams of `model::water_lights` (each: direction
//!    ω_j, μ_j, E_j just below the surface, E_j e^{−c depth/μ_j} at depth), with the sky split
//!    `sky_theta × sky_phi` (default 8 × 16, finer than the GPU's 4 × 8):
//!    * *single*: ∫_0^{s_end} J1(s) e^{−c s} ds with J1 = Σ_j β(ω_j·(−t)) E_j e^{−c depth/μ_j},
//!      in closed form per beam (depth is piecewise linear along the ray: `view`);
//!    * *double*: ∫ J2(s) e^{−c s} ds with J2(P) = ∫₄π β(ω·(−t)) L1(P, ω) dω and
//!      L1(P, ω) = Σ_j β(ω_j·ω) E_j `model::l1_path_integral`(c, depth, μ_j, ω.z,
//!      `model::backward_length`(P, −ω)) — the direction integral by the deterministic
//!      multiple-importance quadrature of `second_order`, J2 evaluated at nodes along the ray
//!      (0, `view_step`/16 doubling up to `view_step`, then growing ×1.2; `view_step` at most
//!      0.5/c_max, [`Setup::view_step`]), ln J2 interpolated by local quadratics
//!      (`view::refine`), then log-linearly on 8 sub-steps each integrated exactly against
//!      e^{−c s};
//!    * *floor* (hit at Q after s_b): ρ(λ) pattern(Q)/π Σ_j E_j e^{−c depth(Q)/μ_j}
//!      max(0, −ω_j·n_b(Q)) e^{−c s_b};
//!    * s_end: the floor (`Bathymetry::ray_distance`) or, in deep water, e^{−c_min s} = 1e-5;
//! 4. *multiple* (optional, `mc_paths` > 0): a Monte Carlo path tracer of the full RTE of the
//!    same model ([`mc`]), tallied by order.
//!
//! The view ray starts at P_s (on the wavy surface, possibly above z = 0 on a crest); points
//! above z = 0 count as depth 0 and J2 and the MC paths use them clamped to z = 0. Cameras
//! under the water are not modelled (the water terms are then 0).
#[path = "sea_colour/mc.rs"]
pub mod mc;
#[path = "sea_colour/second_order.rs"]
mod second_order;
#[cfg(test)]
#[path = "sea_colour/tests.rs"]
mod tests;
#[path = "sea_colour/view.rs"]
mod view;

use glam::Vec3;

use crate::above_water::physics::{path_index, BandOptics};
use crate::kit::spectral_to_image;
use crate::optics::interface::{fresnel_reflectance, refract};
use crate::output::Image;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::sea_colour::model::{water_lights, Bathymetry, WaterLight};
use crate::surface::SurfaceMesh;
use second_order::{Quadrature, Scattering, MAX_COMPONENTS};
pub use view::ViewRay;

/// Accuracy and cost settings of the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceOptions {
    /// First spacing (m) of the J2 nodes along the view ray; later ones grow ×1.2.
    pub view_step: f32,
    /// Directions per strategy of the J2 quadrature for the sun's beam (sky beams: ⅛).
    pub second_order_samples: usize,
    /// Polar beams of the sky split into sky_theta × sky_phi beams (`model::water_lights`).
    pub sky_theta: usize,
    /// Azimuthal beams of the sky.
    pub sky_phi: usize,
    /// Monte Carlo paths per pixel and band; 0 skips the MC.
    pub mc_paths: usize,
    /// Seed of the Monte Carlo's random streams ([`mc::pixel_seed`]).
    pub seed: u64,
    /// Compute the deterministic single, double and floor terms (false: they are 0, and only
    /// the reflection and the Monte Carlo are computed — `reference --multiple` without `--exr`).
    pub deterministic: bool,
    /// Show a progress bar on a terminal.
    pub progress: bool,
}

impl Default for ReferenceOptions {
    /// J2 converged to ~0.1% (see `tests`), sky 8 × 16, no MC.
    fn default() -> Self {
        ReferenceOptions {
            view_step: 0.25,
            second_order_samples: 256,
            sky_theta: 8,
            sky_phi: 16,
            mc_paths: 0,
            seed: 1,
            deterministic: true,
            progress: false,
        }
    }
}

/// Per-pixel spectral radiance in air (W m⁻² sr⁻¹ nm⁻¹), row 0 at the top, `scene.bands.len()`
/// values a pixel, each term separately.
#[derive(Clone, Debug)]
pub struct SeaReference {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// The surface's reflection of the sky and sun.
    pub reflected: Vec<f32>,
    /// Single scattering in the water.
    pub single: Vec<f32>,
    /// Second-order scattering in the water.
    pub double: Vec<f32>,
    /// The floor, seen through the water.
    pub floor: Vec<f32>,
    /// MC, all orders in the water (volume and floor; no surface reflection), if mc_paths > 0.
    pub multiple: Option<Vec<f32>>,
    /// MC by order k = number of interactions (volume scatterings and floor reflections):
    /// [1, 2, ≥ 3]. In deep water order 1 ≈ single and 2 ≈ double; over a floor order 1 also
    /// holds the floor term and order 2 the floor–volume paths the model's double omits.
    pub multiple_by_order: Option<[Vec<f32>; 3]>,
}

impl SeaReference {
    /// reflected + floor + (single if `single`) + (double if `double`).
    pub fn total(&self, single: bool, double: bool) -> Vec<f32> {
        (0..self.reflected.len())
            .map(|i| {
                let mut v = self.reflected[i] + self.floor[i];
                if single {
                    v += self.single[i];
                }
                if double {
                    v += self.double[i];
                }
                v
            })
            .collect()
    }
}

/// Everything shared by the pixels of one scene: the surface mesh, the light, the water's
/// optics per band, the sky's beams in the water, the bottom and the J2 quadrature.
pub struct Setup<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) opts: ReferenceOptions,
    pub(crate) mesh: SurfaceMesh,
    pub(crate) light: Lighting,
    pub(crate) bands: Vec<BandOptics>,
    pub(crate) n_path: f32,
    pub(crate) beams: Vec<WaterLight>,
    pub(crate) bathy: Bathymetry,
    pub(crate) scattering: Scattering,
    /// Attenuation c per band, m⁻¹.
    pub(crate) c: Vec<f32>,
    pub(crate) quad: Quadrature,
}

impl<'a> Setup<'a> {
    /// Builds the setup of `scene` with `opts`; refuses a water whose phase-function
    /// components differ between bands.
    pub fn new(scene: &'a Scene, opts: &ReferenceOptions) -> Result<Setup<'a>, crate::Error> {
        let s = &scene.surface;
        let mesh = SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?;
        let light = Lighting::new(scene);
        let bands = BandOptics::all(scene, &light);
        let n_path = path_index(&bands);
        let (st, sp) = (opts.sky_theta.max(1), opts.sky_phi.max(1));
        let beams = water_lights(scene, &light, n_path, st, sp);
        let iops: Vec<_> = bands.iter().map(|b| scene.water.model.iop(b.lambda)).collect();
        let shapes: Vec<_> = iops[0].components.iter().map(|(_, p)| p.clone()).collect();
        let same = iops
            .iter()
            .all(|i| i.components.iter().map(|(_, p)| p).eq(shapes.iter()));
        if !same || shapes.len() > MAX_COMPONENTS {
            return Err(crate::Error::Unsupported(
                "sea-colour reference: the water's phase-function components must be the same in every band".into(),
            ));
        }
        let scattering = Scattering {
            b: iops
                .iter()
                .map(|i| i.components.iter().map(|(b, _)| *b).collect())
                .collect(),
            shapes,
        };
        let quad = Quadrature::new(&scattering, opts.second_order_samples);
        Ok(Setup {
            scene,
            opts: opts.clone(),
            mesh,
            light,
            c: iops.iter().map(|i| i.c()).collect(),
            bands,
            n_path,
            beams,
            bathy: Bathymetry::from_scene(&scene.bottom),
            scattering,
            quad,
        })
    }

    /// The first spacing of the J2 nodes in use, metres: `view_step`, or 0.5 / c_max where
    /// that is less, so that the nodes resolve J2 near the surface in optical depth (the first
    /// node at most half an optical depth deep).
    pub fn view_step(&self) -> f32 {
        let c_max = self.c.iter().cloned().fold(0.0f32, f32::max);
        if c_max > 0.0 {
            self.opts.view_step.min(0.5 / c_max)
        } else {
            self.opts.view_step
        }
    }

    /// The refracted view ray from surface point `p` along `t`, or None when t does not go
    /// down into the water.
    pub(crate) fn view_ray(&self, p: Vec3, t: Vec3) -> Option<ViewRay> {
        if t.z >= -1e-6 {
            return None;
        }
        let floor = self.bathy.ray_distance(p, t).filter(|s| *s >= 0.0);
        let c_min = self.c.iter().cloned().fold(f32::INFINITY, f32::min).max(1e-6);
        let end = floor.unwrap_or(-(1e-5f32).ln() / c_min);
        Some(ViewRay {
            origin: p,
            dir: t,
            end,
            floor,
        })
    }
}

/// The terms of one camera ray per band, in air.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RayTerms {
    /// The surface's reflection, W m⁻² sr⁻¹ nm⁻¹.
    pub reflected: Vec<f32>,
    /// Single scattering, W m⁻² sr⁻¹ nm⁻¹.
    pub single: Vec<f32>,
    /// Second-order scattering, W m⁻² sr⁻¹ nm⁻¹.
    pub double: Vec<f32>,
    /// The floor, W m⁻² sr⁻¹ nm⁻¹.
    pub floor: Vec<f32>,
    /// The view ray in the water (None: the ray missed the sea or did not enter it).
    pub view: Option<ViewRay>,
    /// T_b / n_b² per band (air ← water).
    pub to_air: Vec<f32>,
}

/// The reference at one camera ray (origin `o`, unit direction `d`): the reflected, single,
/// double and floor terms per band (in air; the water's terms 0 unless
/// `ReferenceOptions::deterministic`). The MC, if wanted, is [`mc::trace`] on `view`.
pub fn shade_ray(setup: &Setup, o: Vec3, d: Vec3) -> RayTerms {
    let nb = setup.bands.len();
    let mut out = RayTerms {
        reflected: vec![0.0; nb],
        single: vec![0.0; nb],
        double: vec![0.0; nb],
        floor: vec![0.0; nb],
        view: None,
        to_air: vec![0.0; nb],
    };
    let Some(hit) = setup.mesh.intersect(o, d, 0.0) else {
        for (v, b) in out.reflected.iter_mut().zip(&setup.bands) {
            *v = setup.light.radiance(d, b.lambda);
        }
        return out;
    };
    let mut n = hit.normal;
    if d.dot(n) > 0.0 {
        n = -n;
    }
    let sigma2 = setup.scene.surface.slope_variance;
    for (v, b) in out.reflected.iter_mut().zip(&setup.bands) {
        *v = super::above_water::reflected(&setup.light, b, d, n, sigma2);
    }
    if n.z <= 0.0 {
        return out; // seen from under the water
    }
    let Some(ray) = refract(d, n, 1.0 / setup.n_path).and_then(|t| setup.view_ray(hit.position, t)) else {
        return out;
    };
    let cos_i = -d.dot(n);
    for (f, b) in out.to_air.iter_mut().zip(&setup.bands) {
        *f = (1.0 - fresnel_reflectance(cos_i, 1.0, b.n)) / (b.n * b.n);
    }
    if setup.opts.deterministic {
        water_terms(setup, &ray, &mut out);
    }
    out.view = Some(ray);
    out
}

/// The single, double and floor terms of a view ray, in air.
fn water_terms(setup: &Setup, ray: &ViewRay, out: &mut RayTerms) {
    let nb = setup.bands.len();
    let sc = &setup.scattering;
    let v = -ray.dir;
    // Single scattering, exact per beam.
    for beam in &setup.beams {
        let p = sc.eval(beam.dir.dot(v));
        for b in 0..nb {
            out.single[b] += sc.vsf(b, &p) * beam.e[b] * ray.beam_integral(setup.c[b], beam.mu);
        }
    }
    // Second order at the nodes.
    let nodes = ray.nodes(setup.view_step());
    let points: Vec<Vec3> = nodes.iter().map(|&s| ray.point(s)).collect();
    let mut j2 = vec![0f32; nodes.len() * nb];
    second_order::j2_at(
        &setup.quad,
        sc,
        &setup.c,
        &setup.beams,
        &setup.bathy,
        v,
        &points,
        &mut j2,
    );
    for b in 0..nb {
        let jb: Vec<f32> = (0..nodes.len()).map(|k| j2[k * nb + b]).collect();
        let (s, j) = view::refine(&nodes, &jb, ray.s_under());
        out.double[b] = view::integrate_nodes(&s, &j, setup.c[b]);
    }
    // Floor.
    if let (Some(sb), Some((albedo, pattern))) = (ray.floor, setup.scene.bottom.material()) {
        let q = ray.origin + ray.dir * sb;
        out.floor = floor_radiance(setup, q, albedo, pattern);
        for b in 0..nb {
            out.floor[b] *= (-setup.c[b] * sb).exp();
        }
    }
    for b in 0..nb {
        let f = out.to_air[b];
        out.single[b] *= f;
        out.double[b] *= f;
        out.floor[b] *= f;
    }
}

/// Lambertian radiance of the floor at Q lit by the beams, per band (in the water).
pub(crate) fn floor_radiance(
    setup: &Setup,
    q: Vec3,
    albedo: &crate::scene::Albedo,
    pattern: crate::scene::BottomPattern,
) -> Vec<f32> {
    let depth = (-q.z).max(0.0);
    let nrm = setup.bathy.normal(q.x, q.y);
    let f = pattern.factor(q.x, q.y) / std::f32::consts::PI;
    let mut out = vec![0f32; setup.bands.len()];
    for beam in &setup.beams {
        let cos = (-beam.dir.dot(nrm)).max(0.0);
        for (b, o) in out.iter_mut().enumerate() {
            *o += beam.e[b] * (-setup.c[b] * depth / beam.mu).exp() * cos;
        }
    }
    for (o, band) in out.iter_mut().zip(&setup.bands) {
        *o *= albedo.at(band.lambda) * f;
    }
    out
}

/// The reference image: every term per pixel (see the module doc).
pub fn render(scene: &Scene, opts: &ReferenceOptions) -> Result<SeaReference, crate::Error> {
    let setup = Setup::new(scene, opts)?;
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = setup.bands.len();
    let mc = opts.mc_paths > 0;
    let per = nb * if mc { 7 } else { 4 };
    let data = super::parallel_rows(w, h, per, opts.progress, |y, row| {
        for x in 0..w {
            let (o, d) = scene.camera.ray(x as f32, y as f32, w, h);
            let t = shade_ray(&setup, o, d);
            let px = &mut row[x * per..(x + 1) * per];
            for b in 0..nb {
                px[b] = t.reflected[b];
                px[nb + b] = t.single[b];
                px[2 * nb + b] = t.double[b];
                px[3 * nb + b] = t.floor[b];
            }
            if let (true, Some(ray)) = (mc, &t.view) {
                let seed = mc::pixel_seed(opts.seed, (y * w + x) as u64);
                let tally = mc::trace(&setup, ray, opts.mc_paths, seed);
                for k in 0..3 {
                    for b in 0..nb {
                        px[(4 + k) * nb + b] = tally.mean[k][b] * t.to_air[b];
                    }
                }
            }
        }
    });
    let term = |k: usize| -> Vec<f32> {
        data.chunks(per)
            .flat_map(|px| px[k * nb..(k + 1) * nb].iter().copied())
            .collect()
    };
    let by_order = mc.then(|| [term(4), term(5), term(6)]);
    let multiple = by_order
        .as_ref()
        .map(|o| (0..o[0].len()).map(|i| o[0][i] + o[1][i] + o[2][i]).collect());
    Ok(SeaReference {
        width: w,
        height: h,
        reflected: term(0),
        single: term(1),
        double: term(2),
        floor: term(3),
        multiple,
        multiple_by_order: by_order,
    })
}

/// `reference --multiple`'s image: the Monte Carlo of all orders plus the surface's reflection
/// (`total`), and its parts as linear sRGB images: `reflected`, `single` (order 1), `second`
/// (order 2), `higher` (orders 3 and beyond), which sum to `total`.
pub struct MultipleLayers {
    /// Reflection + every order, the image `diff` reads.
    pub total: Image,
    /// The parts by name, in the order above.
    pub parts: [(&'static str, Image); 4],
}

/// The layer names of [`MultipleLayers::parts`].
pub const MULTIPLE_LAYERS: [&str; 4] = ["reflected", "single", "second", "higher"];

/// [`render`] with `paths` Monte Carlo paths a pixel and `seed`, the deterministic terms not
/// computed, as [`MultipleLayers`].
pub fn multiple_layers(scene: &Scene, paths: usize, seed: u64, progress: bool) -> Result<MultipleLayers, crate::Error> {
    let opts = ReferenceOptions {
        mc_paths: paths.max(1),
        seed,
        deterministic: false,
        progress,
        ..Default::default()
    };
    let r = render(scene, &opts)?;
    let [o1, o2, o3] = r.multiple_by_order.expect("mc_paths > 0 gives the orders");
    let image = |v: &[f32]| spectral_to_image(r.width, r.height, &scene.bands, v);
    let parts = [&r.reflected, &o1, &o2, &o3].map(|v| image(v));
    // The total from the parts' images, so that the layers sum to it up to rounding.
    let mut total = Image::new(r.width, r.height);
    for (i, p) in total.pixels.iter_mut().enumerate() {
        for part in &parts {
            for (v, q) in p.iter_mut().zip(part.pixels[i]) {
                *v += q;
            }
        }
    }
    crate::kit::check_finite("the Monte Carlo reference image", &scene.name, &total)?;
    let [a, b, c, d] = parts;
    let [na, nb, nc, nd] = MULTIPLE_LAYERS;
    Ok(MultipleLayers {
        total,
        parts: [(na, a), (nb, b), (nc, c), (nd, d)],
    })
}

/// The Monte Carlo of the orders ≥ 3 that §3's corrected method fits its table to
/// ([`crate::sea_colour::OrdersTally`]): `scene`'s water under a flat surface over deep water,
/// the sky split into `sky_split` beams; per way up in `ups` (toward the eye) the radiance of
/// orders ≥ 3 arriving at the surface from below and its standard error, per band, node-major,
/// from `paths` paths a node, node k's stream seeded by [`mc::pixel_seed`]`(seed, k)`.
pub fn orders_beyond_the_second(
    scene: &Scene,
    ups: &[Vec3],
    sky_split: (usize, usize),
    paths: usize,
    seed: u64,
) -> Result<(Vec<f32>, Vec<f32>), crate::Error> {
    use rayon::prelude::*;
    let opts = ReferenceOptions {
        sky_theta: sky_split.0,
        sky_phi: sky_split.1,
        ..Default::default()
    };
    let mut setup = Setup::new(scene, &opts)?;
    setup.bathy = Bathymetry::Infinite;
    let tallies: Vec<mc::Tally> = ups
        .par_iter()
        .enumerate()
        .map(|(k, &up)| {
            let ray = ViewRay {
                origin: Vec3::ZERO,
                dir: -up,
                end: f32::INFINITY,
                floor: None,
            };
            mc::trace(&setup, &ray, paths, mc::pixel_seed(seed, k as u64))
        })
        .collect();
    let mean = tallies.iter().flat_map(|t| t.mean[2].iter().copied()).collect();
    let stderr = tallies.iter().flat_map(|t| t.stderr[2].iter().copied()).collect();
    Ok((mean, stderr))
}
