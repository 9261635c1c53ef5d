//! The reference's view of the caustic light on the objects under the water for the matched
//! comparison (`super::matched`'s docs): per pixel the object point the exact viewing ray meets
//! through the surface, its caustic irradiance, ∂L/∂E, the ambient, and what the refraction
//! mapping's sliced lookup picks on exact geometry ([`Lookup`]).
use glam::{Vec2, Vec3};

use super::{Below, Context, PixelKind, Seen, Settings, KINDS};
use crate::above_water::physics::glitter;
use crate::optics::interface::{reflect, refract};
use crate::scene::Scene;

/// The reference's view of the caustic light on the objects under the water, per pixel (row 0
/// at the top; `bands` values per pixel where it says per band).
#[derive(Clone, Debug)]
pub struct CausticView {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Bands per pixel.
    pub bands: usize,
    /// What each pixel's viewing ray sees first.
    pub kind: Vec<PixelKind>,
    /// The reference's radiance per band, W m⁻² sr⁻¹ nm⁻¹ (with only the light launched over `region`: the
    /// floor and the reflected caustics are incomplete unless it covers the mesh).
    pub radiance: Vec<f32>,
    /// E_c per band, W m⁻² nm⁻¹, at the object point seen through the surface (`ObjectBelow`, else 0).
    pub irradiance: Vec<f32>,
    /// Per band, ∂L/∂E at that point: (1 − R)/n² e^{−c l} ρ/π (`ObjectBelow`, else 0).
    pub gain: Vec<f32>,
    /// Per band, the ambient irradiance E_a(z) at that point, W m⁻² nm⁻¹ (`ObjectBelow`, else 0).
    pub ambient: Vec<f32>,
    /// The object point seen through the surface, metres (`ObjectBelow`, else NaN).
    pub point: Vec<Vec3>,
    /// Its unit normal, toward the eye's side (`ObjectBelow`, else NaN).
    pub normal: Vec<Vec3>,
    /// The exact mirrored ray meets an object (the pixel's radiance depends on its albedo
    /// through the reflection too).
    pub mirror_object: Vec<bool>,
    /// A sun glint: the mirrored ray within 0.5° of the sun's disc, or glitter over a quarter
    /// of the radiance.
    pub glint: Vec<bool>,
    /// Per band, the reference's E_c at the point the refraction mapping of the scene's sliced
    /// object images picks (`sliced_lookup`: exact everywhere but for the choice of the point),
    /// minus E_a where the lookup misses the object (as the GPU's two-albedo difference reads a
    /// point of the floor); `ObjectBelow`, else 0.
    pub sliced: Vec<f32>,
    /// The lookup picked no object point (the ray went on to the floor).
    pub sliced_miss: Vec<bool>,
    /// Distance from the point the lookup picks to the point the exact ray meets, metres
    /// (`ObjectBelow` and picked, else NaN).
    pub sliced_offset: Vec<f32>,
    /// The density-estimation radius used, metres.
    pub radius: f32,
    /// The launch region (min, max on z = 0), metres.
    pub region: (Vec2, Vec2),
}

/// The rectangle on z = 0 through which sunlight can reach the objects' parts under the
/// water: each submerged vertex and each point where an edge crosses z = 0 traced back up the
/// flat-water refracted sun, grown by its depth times the tangent of the steepest slope of the
/// mesh (a refracted ray turns by less than the slope), plus 2 cm and twice the radius. None
/// without objects under the water. (The edges' crossings matter for a face reaching down from
/// above the water, whose deep corners alone trace back to too small a rectangle.)
fn under_region(ctx: &Context, r: f32) -> Option<(Vec2, Vec2)> {
    let s = ctx.light.sun_dir.normalize();
    let t = refract(-s, Vec3::Z, 1.0 / ctx.n_path).filter(|t| t.z < 0.0)?;
    let min_nz = ctx
        .mesh
        .normals
        .iter()
        .map(|n| n.normalize_or(Vec3::Z).z)
        .fold(1.0f32, f32::min);
    let tan = (1.0 - min_nz * min_nz).max(0.0).sqrt() / min_nz.max(0.05);
    let mut lo = Vec2::INFINITY;
    let mut hi = Vec2::NEG_INFINITY;
    for p in ctx.objects.submerged_points() {
        let q = (p - t * (p.z / t.z)).truncate();
        let m = -p.z * tan + 0.02 + 2.0 * r;
        lo = lo.min(q - Vec2::splat(m));
        hi = hi.max(q + Vec2::splat(m));
    }
    lo.cmple(hi).all().then_some((lo, hi))
}

/// The reference with `set`, rays launched only over `region` (None: where light can reach the
/// objects under the water; the floor's and the reflected caustics are then incomplete and
/// left at 0), and per pixel what the caustic comparison needs.
pub fn caustic_view(scene: &Scene, set: Settings, region: Option<(Vec2, Vec2)>) -> Result<CausticView, crate::Error> {
    caustic_view_with(scene, set, region, Lookup::Gpu)
}

/// Which refraction-mapping lookup [`CausticView::sliced`] emulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lookup {
    /// `stacks.glsl`'s lookup (the first slab covered at its mid-plane crossing, one secant
    /// step) in the thesis's images, projected straight down.
    Gpu,
    /// The same, bridging the cracks at the sample planes (see `sliced_lookup_at`).
    Bridged,
    /// The lookup with the slabs' images projected along the camera's mean refracted viewing
    /// direction (refract(forward, +z)) instead of straight down, as the GPU has them
    /// (`surface_caustics::slices::Stack::refraction`): faces turned to the eye are seen in the
    /// images as the rays see them.
    Oblique,
    /// [`Lookup::Oblique`] with the cracks at the sample planes bridged from the lower half of
    /// the slab above (see `sliced_lookup_at`): the GPU's lookup.
    ObliqueBridged,
}

/// [`caustic_view`] with the sliced lookup `lookup`.
pub fn caustic_view_with(
    scene: &Scene,
    set: Settings,
    region: Option<(Vec2, Vec2)>,
    lookup: Lookup,
) -> Result<CausticView, crate::Error> {
    let bridge = match lookup {
        Lookup::Bridged => Some(1.0),
        Lookup::ObliqueBridged => Some(0.5),
        _ => None,
    };

    let ctx = Context::new(scene)?;
    let (w, h) = (scene.image.width, scene.image.height);
    let nb = ctx.bands.len();
    let r = set.radius();
    let aspect = w as f32 / h as f32;
    let forward = scene.camera.frame(aspect).forward;
    let proj = match lookup {
        Lookup::Oblique | Lookup::ObliqueBridged => refract(forward, Vec3::Z, 1.0 / ctx.n_path)
            .filter(|t| t.z < -0.05)
            .unwrap_or(Vec3::NEG_Z),
        _ => Vec3::NEG_Z,
    };
    let region = region
        .or_else(|| under_region(&ctx, r))
        .unwrap_or((ctx.mesh.min, ctx.mesh.min));
    let est = ctx.estimate_in(set, Some(region), &[], false);
    let cos_glint = (ctx.light.sun_cos_radius().acos() + 0.5f32.to_radians()).cos();
    let sigma2 = scene.surface.slope_variance;
    let p = &scene.surface_caustics;
    let deepest = ctx.objects.positions().map(|q| -q.z).fold(0.0f32, f32::max);
    let slabs = ((deepest / p.spacing).ceil() as usize).clamp(1, p.planes.max(1));
    // Per pixel: radiance, E, gain, ambient, sliced (nb each), point, normal (3 each), kind,
    // flags.
    let per = 5 * nb + 9;
    let packed = crate::reference::parallel_rows(w, h, per, false, |y, row| {
        let mut scratch = vec![0.0; nb];
        for x in 0..w {
            let (o, d) = scene.camera.ray(x as f32, y as f32, w, h);
            let px = &mut row[x * per..(x + 1) * per];
            let (l, rest) = px.split_at_mut(nb);
            let (e, rest) = rest.split_at_mut(nb);
            let (g, rest) = rest.split_at_mut(nb);
            let (a, rest) = rest.split_at_mut(nb);
            let (sl, rest) = rest.split_at_mut(nb);
            let kind = ctx.shade(&est, o, d, l, e, &mut scratch);
            rest[..6].fill(f32::NAN);
            rest[8] = f32::NAN;
            rest[6] = kind as u8 as f32;
            rest[7] = 0.0;
            let Seen::Surface { hit, n, below } = ctx.look(o, d) else {
                continue;
            };
            let mut m = reflect(d, n);
            m.z = m.z.abs();
            let m = m.normalize();
            let mirror = ctx.objects.hit(hit.position, m, 1e-4, f32::INFINITY).is_some();
            let cos_i = -d.dot(n);
            let glint = !mirror && sun_glint(&ctx, (d, n, m), l, sigma2, cos_glint);
            let mut miss = false;
            if let Below::Object(oh) = below {
                let t = refract(d, n, 1.0 / ctx.n_path).unwrap_or(d);
                match sliced_lookup(&ctx, hit.position, t, p.spacing, slabs, bridge, proj) {
                    Some((q, qn)) => {
                        rest[8] = (q - oh.p).length();
                        est.under.irradiance(q, qn, sl)
                    }
                    None => {
                        miss = true;
                        for (v, band) in sl.iter_mut().zip(&ctx.bands) {
                            *v = -band.under.ambient(oh.p.z);
                        }
                    }
                }
                for (b, band) in ctx.bands.iter().enumerate() {
                    let rr = band.reflectance(cos_i);
                    let nn = band.under.n;
                    g[b] = (1.0 - rr) / (nn * nn) * (-band.under.c * oh.t).exp() * oh.albedo / std::f32::consts::PI;
                    a[b] = band.under.ambient(oh.p.z);
                }
                rest[..3].copy_from_slice(&oh.p.to_array());
                rest[3..6].copy_from_slice(&oh.ng.to_array());
            } else {
                e.fill(0.0);
            }
            rest[7] = (glint as u8 | (mirror as u8) << 1 | (miss as u8) << 2) as f32;
        }
    });
    Ok(CausticView::unpack(&packed, (w, h, nb), r, region))
}

impl CausticView {
    /// The view from the rows' packed values: per pixel radiance, E, gain, ambient, sliced
    /// (`nb` each), point, normal (3 each), kind, flags, the sliced lookup's offset.
    fn unpack(packed: &[f32], (w, h, nb): (usize, usize, usize), r: f32, region: (Vec2, Vec2)) -> CausticView {
        let per = 5 * nb + 9;
        let mut v = CausticView {
            width: w,
            height: h,
            bands: nb,
            kind: Vec::with_capacity(w * h),
            radiance: Vec::with_capacity(w * h * nb),
            irradiance: Vec::with_capacity(w * h * nb),
            gain: Vec::with_capacity(w * h * nb),
            ambient: Vec::with_capacity(w * h * nb),
            point: Vec::with_capacity(w * h),
            normal: Vec::with_capacity(w * h),
            mirror_object: Vec::with_capacity(w * h),
            glint: Vec::with_capacity(w * h),
            sliced: Vec::with_capacity(w * h * nb),
            sliced_miss: Vec::with_capacity(w * h),
            sliced_offset: Vec::with_capacity(w * h),
            radius: r,
            region,
        };
        for px in packed.chunks_exact(per) {
            let (l, rest) = px.split_at(nb);
            let (e, rest) = rest.split_at(nb);
            let (g, rest) = rest.split_at(nb);
            let (a, rest) = rest.split_at(nb);
            let (sl, rest) = rest.split_at(nb);
            v.sliced.extend_from_slice(sl);
            v.radiance.extend_from_slice(l);
            v.irradiance.extend_from_slice(e);
            v.gain.extend_from_slice(g);
            v.ambient.extend_from_slice(a);
            v.point.push(Vec3::new(rest[0], rest[1], rest[2]));
            v.normal.push(Vec3::new(rest[3], rest[4], rest[5]));
            v.kind.push(KINDS[rest[6] as usize]);
            let f = rest[7] as u8;
            v.glint.push(f & 1 != 0);
            v.mirror_object.push(f & 2 != 0);
            v.sliced_miss.push(f & 4 != 0);
            v.sliced_offset.push(rest[8]);
        }
        v
    }
}

/// Whether the sun's glint rules the radiance `l` of a surface pixel seen along `d` (surface
/// normal `n`, mirror direction `m`): the sub-grid glitter over a quarter of it when the
/// surface has sub-grid slopes (variance `sigma2`), else the mirror direction within the sun's
/// disc grown by half a degree (`cos_glint`).
fn sun_glint(ctx: &Context, (d, n, m): (Vec3, Vec3, Vec3), l: &[f32], sigma2: f32, cos_glint: f32) -> bool {
    let sun = ctx.light.sun_dir.normalize();
    if sigma2 > 0.0 {
        let lsum: f32 = l.iter().sum();
        let gl: f32 = ctx
            .bands
            .iter()
            .map(|b| glitter(-d, n, sun, sigma2, b.under.e_sun, b.under.n))
            .sum();
        gl > 0.25 * lsum
    } else {
        m.dot(sun) >= cos_glint
    }
}

/// The refraction mapping of `surface_caustics` (`glsl/surface_caustics/stacks.glsl`) on exact
/// geometry: the slabs of `spacing` between horizontal planes, each image the objects' surface
/// between its planes seen from straight above (what a ray cast down from the slab's top plane
/// meets before its bottom plane; no texels). The refracted ray from `o` along `t` takes the
/// first slab covered where it crosses the slab's mid-plane, then one secant step to where it
/// reaches the depth stored there (kept if still covered). Gives the stored point and its
/// normal (turned up, the side seen from above), None when no slab is covered.
///
/// With `bridge` = Some(f), a slab not covered at the crossing also looks at the slab above it
/// at the same point, and takes its surface if the ray has passed below it there and it lies
/// in the lowest f × spacing of that slab (`Lookup::Bridged`: f = 1, `Lookup::ObliqueBridged`
/// and `stacks.glsl`: f = ½): without it a
/// surface crossed just under a sample plane and facing the eye lies above the ray's crossing
/// of the next mid-plane and below its crossing of this one, so neither slab is covered and the
/// ray falls through the object to whatever lies beneath (the floor, or the inside of the
/// object's bottom), on a share of the pixels that does not shrink with the spacing. The
/// bridge makes the error fall steadily with more planes but takes the wrong surface where a
/// ray went in through a steep wall under an overhang (biased bright at few planes): straight
/// down a diagnostic of the cracks, not a fix. With the images projected along the view and
/// f = ½ (the GPU's) it is a small gain (f = 1 is a loss).
///
/// `proj` is the direction the slabs' images are projected along (unit, going down): −z as on
/// the GPU, or (`Lookup::Oblique`) the camera's mean refracted viewing direction.
fn sliced_lookup_at(
    ctx_objects: &dyn Fn(Vec3, Vec3, f32) -> Option<(Vec3, Vec3)>,
    o: Vec3,
    t: Vec3,
    spacing: f32,
    slabs: usize,
    bridge: Option<f32>,
    proj: Vec3,
) -> Option<(Vec3, Vec3)> {
    // What the slab whose top plane is at depth `top` stores where `q` projects.
    let stored = |q: Vec3, top: f32| {
        let start = q + proj * ((-top - q.z) / proj.z);
        ctx_objects(start, proj, spacing / -proj.z)
    };
    let dn = -t.z;
    if dn <= 1e-5 {
        return None;
    }
    let on = -o.z;
    for j in 0..slabs {
        let mid = (j as f32 + 0.5) * spacing;
        let s = (mid - on) / dn;
        if s <= 0.0 {
            continue;
        }
        let top = j as f32 * spacing;
        let at = |s: f32| stored(o + t * s, top);
        let Some(first) = at(s) else {
            if let (Some(reach), true) = (bridge, j > 0) {
                if let Some(prev) = stored(o + t * s, (j as f32 - 1.0) * spacing) {
                    if -prev.0.z <= mid && -prev.0.z >= top - reach * spacing {
                        return Some(prev);
                    }
                }
            }
            continue;
        };
        let s2 = (-first.0.z - on) / dn;
        if s2 > 0.0 {
            if let Some(second) = at(s2) {
                return Some(second);
            }
        }
        return Some(first);
    }
    None
}

/// [`sliced_lookup_at`] against the reference's objects.
fn sliced_lookup(
    ctx: &Context,
    o: Vec3,
    t: Vec3,
    spacing: f32,
    slabs: usize,
    bridge: Option<f32>,
    proj: Vec3,
) -> Option<(Vec3, Vec3)> {
    let cast = |start: Vec3, dir: Vec3, t_max: f32| {
        let h = ctx.objects.hit(start, dir, 0.0, t_max)?;
        Some((h.p, h.ng)) // ng is turned toward the start: the side seen along `proj`
    };
    sliced_lookup_at(&cast, o, t, spacing, slabs, bridge, proj)
}

impl CausticView {
    /// Whether pixel i takes part in the caustic comparison: an object under the water seen
    /// through the surface (with the second render dimmed only under the water,
    /// [`super::dimmed_below_water`], an object in the mirror does not change between them).
    pub fn valid(&self, i: usize) -> bool {
        self.kind[i] == PixelKind::ObjectBelow
            && self.gain[i * self.bands..(i + 1) * self.bands].iter().all(|&g| g > 0.0)
    }

    /// The GPU's caustic irradiance per pixel and band from two GPU renders (spectral
    /// radiance) with the objects' albedo ρ (`full`) and `ratio` ρ (`scaled`); 0 where the
    /// pixel is not [`CausticView::valid`].
    pub fn gpu_irradiance(&self, full: &[f32], scaled: &[f32], ratio: f32) -> Vec<f32> {
        let nb = self.bands;
        let mut out = vec![0.0; self.width * self.height * nb];
        for i in 0..self.width * self.height {
            if !self.valid(i) {
                continue;
            }
            for b in 0..nb {
                let k = i * nb + b;
                out[k] = (full[k] - scaled[k]) / ((1.0 - ratio) * self.gain[k]) - self.ambient[k];
            }
        }
        out
    }
}
