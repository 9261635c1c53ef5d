//! The CPU ground truth for §5 (Iwasaki, Dobashi & Nishita, "A Fast Rendering Method for
//! Refractive and Reflective Caustics Due to Water Surfaces", CGF 22(3), 2003): the view from
//! above the water, with the physics of `surface_caustics::model` and none of the GPU's
//! discretisations (no sliced object images, sample planes, illumination volumes, shadow maps
//! or textures).
//!
//! **Viewing rays** (one per pixel centre, [`crate::scene::Camera::ray`]) meet the first of the
//! objects (a BVH, exact ray–triangle) and the exact surface mesh (`SurfaceMesh::intersect`,
//! its interpolated shading normal n, as the GPU uses):
//! - an object above the water returns `Band::above_water(ρ, E_sun max(0, n·s) V_s, E_refl)`,
//!   V_s by a shadow ray toward the sun against the objects, E_refl the reflective caustics;
//! - the surface returns `Band::at_surface(−d·n, L_reflected, L_water)` plus, for a slope
//!   variance σ² > 0, the sub-grid glitter (`above_water::physics::glitter`, with its own
//!   Fresnel factor, whether or not an object is in the mirror). L_reflected follows the
//!   mirrored ray r = reflect(d, n) (r.z made ≥ 0, as `reference::above_water::reflected`): an
//!   object above the water as above, else the sky — with the sun's disc for σ² = 0, without it
//!   for σ² > 0 (the glitter stands in for it). This is `reference::above_water::reflected`
//!   before its Fresnel factor, which `at_surface` applies once. L_water follows the refracted
//!   ray t = refract(d, n, 1/n_path) to the first object or the floor plane z = −depth:
//!   `Band::through_water(Band::under_water(ρ, E_c, z), l)`, l the path length, E_c the
//!   refractive caustic irradiance there; nothing met (or t going up): L_w, the deep water.
//!   Neither ray meets the surface again. A viewing ray going down through the open wall
//!   between a wavy mesh border and the plane z = 0 around the mesh meets the water where it
//!   crosses z = 0 (normal +z).
//!
//! **Caustic irradiance** by light tracing from the sun (`trace`: stratified jittered rays
//! over the surface mesh, blocked by the objects above the water, split at the surface into
//! the refracted ray, Φ T e^{−c l}, and the reflected ray, Φ R) and density estimation
//! (`density`: an Epanechnikov kernel over a disc of radius r on objects; on the floor bins of
//! side h = r √π, as many rays a bin as a disc, with cloud-in-cell deposits and bilinear
//! reconstruction). The estimate is flux per area of the receiving surface, so it
//! already holds the cosine (unlike §4's E_⊥ max(0, −r·n)). By default r is chosen so that a
//! disc on a horizontal surface under unfocused light holds [`TARGET_DEPOSITS`] rays,
//! r = √(N / (π ρ)) for ρ rays per m² (1.8 cm at the default 10⁵ m⁻²): the estimate is
//! blurred with a standard deviation of r/√6 per axis on objects and about r on the floor
//! (0.58 h), and its noise is about 1/√(0.75 N) (≈ 12%) on objects and 1/√(4.3 N/π) (≈ 9%) on
//! the floor for independent rays, far less for the stratified rays where
//! the light is smooth; focused caustics hold more deposits and are less noisy in relative
//! terms. Memory: deposits are kept only on objects; the floor has bins over the part the
//! camera sees (or the points asked for), at most 16 M values.
//!
//! **Matched comparison** ([`matched_error`], `matched`): the GPU's caustic irradiance on the
//! objects under the water, read from two GPU renders that differ only in the objects' albedo,
//! against this reference with a 2.5 mm kernel, both box-filtered over 8 × 8 sub-pixels; with the
//! refraction mapping's lookup emulated on exact geometry ([`CausticView::sliced`]) to tell the
//! slicing's error from the rest, and the radiance error with the sun's glints masked.
mod density;
mod geometry;
mod matched;
mod shade;
#[cfg(test)]
mod tests;
mod trace;
mod view;

use glam::{Vec2, Vec3};

use crate::kit::spectral_to_image;
use crate::optics::interface::refract;
use crate::output::Image;
use crate::reference::light_trace::RayGrid;
use crate::scene::lighting::Lighting;
use crate::scene::Scene;
use crate::surface::{SurfaceHit, SurfaceMesh};
use crate::surface_caustics::model::{self, Band};
use density::{FloorBins, PhotonGrid};
use geometry::{floor_hit, ObjectHit, Objects};
use trace::Tracer;

pub use matched::{box_compare, dimmed_below_water, matched_error, Compared, Matched, MatchedSettings};
pub use view::{caustic_view, caustic_view_with, CausticView, Lookup};

/// Deposits in a disc of radius r on a surface under unfocused light, by default (a count).
pub const TARGET_DEPOSITS: f32 = 100.0;
/// Most floor-bin values (bins × bands) kept: 16 M (128 MB).
const MAX_BIN_VALUES: usize = 16 << 20;

/// Sampling settings of the reference.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Light-tracing rays per square metre of the surface mesh (horizontal).
    pub rays_per_m2: f32,
    /// Density-estimation radius r, metres; None: √(TARGET_DEPOSITS / (π rays_per_m2)).
    pub radius: Option<f32>,
    /// Seed of the rays' jitter.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            rays_per_m2: 100_000.0,
            radius: None,
            seed: 1,
        }
    }
}

impl Settings {
    /// The density-estimation radius r, metres.
    pub fn radius(&self) -> f32 {
        self.radius
            .unwrap_or_else(|| (TARGET_DEPOSITS / (std::f32::consts::PI * self.rays_per_m2.max(1e-6))).sqrt())
    }
}

/// What a pixel's viewing ray sees first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelKind {
    /// Nothing: the sky.
    Sky,
    /// An object above the water, directly.
    ObjectAbove,
    /// The surface, and through it an object under the water.
    ObjectBelow,
    /// The surface, and through it the floor.
    Floor,
    /// The surface, and through it deep water (nothing met).
    Deep,
}

/// The reference's result, per pixel (row 0 at the top; `bands` values per pixel).
#[derive(Clone, Debug)]
pub struct Output {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Bands per pixel.
    pub bands: usize,
    /// Spectral radiance, W m⁻² sr⁻¹ nm⁻¹.
    pub spectral: Vec<f32>,
    /// What each pixel's viewing ray sees first.
    pub kind: Vec<PixelKind>,
    /// Refractive caustic irradiance E_c, W m⁻² nm⁻¹, at the underwater point seen through the surface
    /// (`ObjectBelow`, `Floor`; 0 elsewhere).
    pub irradiance: Vec<f32>,
    /// Reflective caustic irradiance E_refl, W m⁻² nm⁻¹, at the object point seen directly (`ObjectAbove`;
    /// 0 elsewhere).
    pub reflective: Vec<f32>,
    /// The density-estimation radius used, metres.
    pub radius: f32,
}

/// Renders `scene` with the default settings: (image, spectral per pixel, row 0 at the top).
pub fn render(scene: &Scene, progress: bool) -> Result<(Image, Vec<f32>), crate::Error> {
    let out = render_with(scene, Settings::default(), progress)?;
    let image = spectral_to_image(out.width, out.height, &scene.bands, &out.spectral);
    Ok((image, out.spectral))
}

/// The reference with explicit settings.
pub fn render_with(scene: &Scene, set: Settings, progress: bool) -> Result<Output, crate::Error> {
    let ctx = Context::new(scene)?;
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = ctx.bands.len();
    // The floor the camera sees through the surface mesh, for the bins (not through the flat
    // sea beyond it, which reaches the horizon: no sun ray is traced there).
    let seen = crate::reference::parallel_rows(w, h, 2, false, |y, row| {
        for x in 0..w {
            let (o, d) = scene.camera.ray(x as f32, y as f32, w, h);
            let q = match ctx.look(o, d) {
                Seen::Surface {
                    hit,
                    below: Below::Floor { p, .. },
                    ..
                } if hit.inside_mesh => p.truncate(),
                _ => Vec2::NAN,
            };
            row[2 * x..2 * x + 2].copy_from_slice(&[q.x, q.y]);
        }
    });
    let floor_pts: Vec<Vec2> = seen
        .chunks_exact(2)
        .map(|c| Vec2::new(c[0], c[1]))
        .filter(|p| p.is_finite())
        .collect();
    let est = ctx.estimate_in(set, None, &floor_pts, progress);
    let per = 3 * nb + 1;
    let packed = crate::reference::parallel_rows(w, h, per, progress, |y, row| {
        for x in 0..w {
            let (o, d) = scene.camera.ray(x as f32, y as f32, w, h);
            let px = &mut row[x * per..(x + 1) * per];
            let (l, rest) = px.split_at_mut(nb);
            let (e, rest) = rest.split_at_mut(nb);
            let (er, k) = rest.split_at_mut(nb);
            k[0] = ctx.shade(&est, o, d, l, e, er) as u8 as f32;
        }
    });
    let mut out = Output {
        width: w,
        height: h,
        bands: nb,
        spectral: Vec::with_capacity(w * h * nb),
        kind: Vec::with_capacity(w * h),
        irradiance: Vec::with_capacity(w * h * nb),
        reflective: Vec::with_capacity(w * h * nb),
        radius: set.radius(),
    };
    for px in packed.chunks_exact(per) {
        out.spectral.extend_from_slice(&px[..nb]);
        out.irradiance.extend_from_slice(&px[nb..2 * nb]);
        out.reflective.extend_from_slice(&px[2 * nb..3 * nb]);
        out.kind.push(KINDS[px[3 * nb] as usize]);
    }
    Ok(out)
}

/// The refractive caustic irradiance per point and band at under-water `points` (position,
/// unit normal of the side that is lit and seen): on the floor plane (a point within 1 mm of
/// it with n.z > 0.5) from the bins, elsewhere from the deposits on the objects.
pub fn caustic_irradiance(
    scene: &Scene,
    set: Settings,
    points: &[(Vec3, Vec3)],
) -> Result<Vec<Vec<f32>>, crate::Error> {
    let ctx = Context::new(scene)?;
    let on_floor = |p: Vec3, n: Vec3| ctx.floor.is_some_and(|d| (p.z + d).abs() < 1e-3 && n.z > 0.5);
    let floor_pts: Vec<Vec2> = points
        .iter()
        .filter(|(p, n)| on_floor(*p, *n))
        .map(|(p, _)| p.truncate())
        .collect();
    let est = ctx.estimate(set, &floor_pts);
    Ok(points
        .iter()
        .map(|&(p, n)| {
            let mut e = vec![0.0; ctx.bands.len()];
            if on_floor(p, n) {
                est.bins.irradiance(p.truncate(), &mut e);
            } else {
                est.under.irradiance(p, n.normalize_or(Vec3::Z), &mut e);
            }
            e
        })
        .collect())
}

const KINDS: [PixelKind; 5] = [
    PixelKind::Sky,
    PixelKind::ObjectAbove,
    PixelKind::ObjectBelow,
    PixelKind::Floor,
    PixelKind::Deep,
];

/// What a viewing ray meets.
enum Seen {
    Sky,
    Above(ObjectHit),
    Surface {
        hit: SurfaceHit,
        /// Shading normal turned toward the eye.
        n: Vec3,
        below: Below,
    },
}

/// What the refracted viewing ray meets (path lengths in metres).
enum Below {
    Object(ObjectHit),
    Floor { p: Vec3, l: f32 },
    Deep,
}

/// The density estimates of one light-tracing run.
struct Estimates {
    under: PhotonGrid,
    reflected: PhotonGrid,
    bins: FloorBins,
    /// Σ Φ T of the rays entering the water, per band (for the energy test).
    #[allow(dead_code)]
    transmitted: Vec<f64>,
}

/// The scene as the reference sees it.
struct Context<'a> {
    scene: &'a Scene,
    light: Lighting,
    bands: Vec<Band>,
    n_path: f32,
    mesh: SurfaceMesh,
    objects: Objects,
    floor: Option<f32>,
}

impl<'a> Context<'a> {
    fn new(scene: &'a Scene) -> Result<Context<'a>, crate::Error> {
        let light = Lighting::new(scene);
        let bands = Band::all(scene, &light);
        let under: Vec<_> = bands.iter().map(|b| b.under.clone()).collect();
        let s = &scene.surface;
        Ok(Context {
            n_path: model::path_index(&under),
            mesh: SurfaceMesh::build(&s.field, s.time, s.min, s.max, s.cells[0], s.cells[1])?,
            objects: Objects::new(scene)?,
            floor: geometry::floor_depth(scene)?,
            scene,
            light,
            bands,
        })
    }

    /// Light tracing with `set`, floor bins over the bounding box of `floor_pts`.
    fn estimate(&self, set: Settings, floor_pts: &[Vec2]) -> Estimates {
        self.estimate_in(set, None, floor_pts, false)
    }

    /// [`Context::estimate`] with the launch grid over `region` (min, max on z = 0, clipped to
    /// the mesh) instead of the whole mesh: only light entering the water there is traced.
    fn estimate_in(
        &self,
        set: Settings,
        region: Option<(Vec2, Vec2)>,
        floor_pts: &[Vec2],
        progress: bool,
    ) -> Estimates {
        let mut grid = RayGrid::over_mesh(&self.mesh, set.rays_per_m2, set.seed);
        if let Some((lo, hi)) = region {
            let (lo, hi) = (lo.max(self.mesh.min), hi.min(self.mesh.max).max(lo.max(self.mesh.min)));
            let per_m = set.rays_per_m2.max(0.0).sqrt();
            let size = hi - lo;
            grid = RayGrid {
                min: lo,
                max: hi,
                nx: ((size.x * per_m).ceil() as usize).max(1),
                ny: ((size.y * per_m).ceil() as usize).max(1),
                seed: set.seed,
            };
        }
        let ray_flux: Vec<f32> = self
            .bands
            .iter()
            .map(|b| grid.ray_flux(self.light.sun_dir, b.under.e_sun))
            .collect();
        let (lo, hi) = floor_pts
            .iter()
            .fold((Vec2::INFINITY, Vec2::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let r = set.radius();
        let nb = self.bands.len();
        // h = r √π: a bin holds as many rays as the disc (N under unfocused light).
        let bins = FloorBins::new(lo, hi, r * std::f32::consts::PI.sqrt(), &ray_flux, MAX_BIN_VALUES / nb);
        let tracer = Tracer {
            mesh: &self.mesh,
            objects: &self.objects,
            floor: self.floor,
            sun: self.light.sun_dir,
            n_path: self.n_path,
            n_band: self.bands.iter().map(|b| b.under.n).collect(),
            c_band: self.bands.iter().map(|b| b.under.c).collect(),
            grid,
            ray_flux,
        };
        // Its cost is the launch region's area × rays_per_m2, whatever the image's size.
        let bar = crate::reference::progress_bar(progress, tracer.grid.ny, "light tracing", "rows of rays");
        let traced = tracer.run(&bins, bar.as_deref());
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        Estimates {
            under: PhotonGrid::new(traced.under, r),
            reflected: PhotonGrid::new(traced.reflected, r),
            bins,
            transmitted: traced.transmitted,
        }
    }

    fn look(&self, o: Vec3, d: Vec3) -> Seen {
        let far = self.scene.camera.far;
        // A ray going down that misses the mesh slipped through the open wall between the
        // mesh's border and the plane z = 0 around it: it meets the water where it crosses z = 0.
        let gap = || {
            let t = -o.z / d.z;
            (d.z < 0.0 && t > 0.0).then(|| SurfaceHit {
                t,
                position: o + d * t,
                normal: Vec3::Z,
                geometric_normal: Vec3::Z,
                inside_mesh: false,
            })
        };
        // The mesh within the far plane; beyond its border the sea continues to the horizon
        // (as the GPU's background pass draws it, unclipped by the far plane).
        let surf = self.mesh.intersect(o, d, 0.0).filter(|s| s.t <= far).or_else(gap);
        if let Some(h) = self.objects.hit(o, d, 0.0, surf.map_or(far, |s| s.t)) {
            return Seen::Above(h);
        }
        let Some(hit) = surf else { return Seen::Sky };
        let n = if d.dot(hit.normal) > 0.0 {
            -hit.normal
        } else {
            hit.normal
        };
        let p = hit.position;
        let below = match refract(d, n, 1.0 / self.n_path).filter(|t| t.z < 0.0) {
            None => Below::Deep,
            Some(t) => {
                let t_floor = floor_hit(self.floor, p, t);
                match self.objects.hit(p, t, 1e-5, t_floor.unwrap_or(f32::INFINITY)) {
                    Some(o) => Below::Object(o),
                    None => match t_floor {
                        Some(l) => Below::Floor { p: p + t * l, l },
                        None => Below::Deep,
                    },
                }
            }
        };
        Seen::Surface { hit, n, below }
    }
}
