//! `waterlight render --dump-caustics DIR` (§4.2): the light the illumination volumes carry, as
//! scene-referred OpenEXR (32-bit float, one channel per wavelength band named `E_<nm>nm`),
//! each file written whole or not at all (`output::write_atomic`).
//!
//! - `plane_{k:02}.exr`, k = 1 … planes: the horizontal irradiance E_h (W m⁻² nm⁻¹) on sample
//!   plane k (depth k · spacing), as the GPU forms it for §4.2 and §5.1 (the pass of
//!   `planes`). The map spans the surface grid's xy extent grown to hold every cross-section
//!   down to the deepest plane (the rays drift sideways), [`PLANE_TEXELS_PER_CELL`] texels per
//!   surface cell; row 0 is the largest y (seen from above, +x right, +y up); texel centres at
//!   `min + (i + ½) texel`. Extents, depths and bands are in `planes.json`.
//! - `objects.exr`: the caustic irradiance on the objects and the floor as the eye sees them
//!   (the figure-7 stencil passes' target, W m⁻² nm⁻¹ on the surface, before albedo), row 0 at
//!   the top, with the world position of each pixel's surface point in `X`, `Y`, `Z` (metres)
//!   and `covered` (1 where a surface is seen, else 0 and X = Y = Z = 0): a point list too.
//!
//! With `--dump-area` ([`Underwater::dump_area_average`]), the same light as a photon
//! tracer's film records it: each texel the flux through it divided by its area.
//!
//! - `area_plane_{k:02}.exr`: sample plane k; `area_floor.exr`: the floor's own plane, when the
//!   floor is flat (`bottom.kind = "constant"`) and no sample plane lies at its depth. Each
//!   cross-section of an illumination volume carries the linear interpolant of its corners'
//!   E_h (as the pass of `planes` draws it); its integral over each texel is exact (the
//!   cross-section clipped to the texel, a linear function's integral being the clipped area
//!   times its value at the centroid), so no caustic line finer than a texel is lost. On the
//!   floor's plane the volumes are cut at the floor's depth as at a sample plane
//!   (E_h = Φ T_v e^{−c l_v} / A_h(d)): what a sample plane there would hold, not the thesis's
//!   interpolation between the planes (`objects.exr` has that).
//! - Square texels of `--dump-texel` metres (default a quarter of a surface cell), aligned to
//!   the world's origin (texel edges at multiples of the texel), over every cross-section at the
//!   map's depth; row 0 at the largest y. Extents, depths and bands are in `area.json`.
use std::path::Path;

use ::exr::prelude::{AnyChannel, AnyChannels, Encoding, FlatSamples, Layer, LayerAttributes, SmallVec, WritableImage};
use glam::{Mat4, Vec2, Vec3, Vec4};
use serde::Serialize;

use super::{Parts, Underwater};
use crate::gl::{Context, FloatTarget, Geometry, Primitive};
use crate::output::{write_atomic, write_json, OutputError};

/// Plane-map texels per surface grid cell along each axis.
pub const PLANE_TEXELS_PER_CELL: usize = 4;

/// The sample-plane maps: spectral E_h per texel for every plane, their xy extent, their size.
pub type PlaneMaps = (Vec<Vec<f32>>, (Vec2, Vec2), [usize; 2]);

/// `planes.json`: where the plane maps lie.
#[derive(Serialize)]
struct PlanesInfo {
    /// xy extent of every `plane_{k:02}.exr`, metres.
    min: [f32; 2],
    max: [f32; 2],
    width: usize,
    height: usize,
    /// Texel size, metres (x, y).
    texel: [f32; 2],
    /// Depth of plane k (file `plane_{k:02}.exr`) at index k − 1, metres.
    depths: Vec<f32>,
    bands_nm: Vec<f32>,
    units: &'static str,
}

/// `area.json`: where the area-averaged maps lie.
#[derive(Serialize)]
struct AreaMapsInfo {
    /// Texel side, metres (square texels, edges at multiples of it).
    texel: f32,
    maps: Vec<AreaInfo>,
    /// The floor's depth when it is flat, metres.
    floor_depth: Option<f32>,
    /// The sample plane (1-based) the flat floor lies on, if any: its map is that plane's.
    floor_on_plane: Option<usize>,
    bands_nm: Vec<f32>,
    units: &'static str,
}

/// One map of `area.json`.
#[derive(Serialize)]
struct AreaInfo {
    file: String,
    /// Metres below z = 0.
    depth: f32,
    /// xy extent, metres.
    min: [f32; 2],
    max: [f32; 2],
    width: usize,
    height: usize,
}

/// The plane maps' extent: the surface grid's, grown to every cross-section's corners.
fn plane_extent(u: &Underwater) -> (Vec2, Vec2) {
    let s = &u.scene.surface;
    let (mut lo, mut hi) = (s.min, s.max);
    for p in u.data.illumination.verts.positions.chunks_exact(3) {
        lo = lo.min(Vec2::new(p[0], p[1]));
        hi = hi.max(Vec2::new(p[0], p[1]));
    }
    (lo, hi)
}

/// Writes a float image with the named channels (row 0 first), atomically.
fn write_channels(
    path: &Path,
    width: usize,
    height: usize,
    channels: Vec<(String, Vec<f32>)>,
) -> Result<(), OutputError> {
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = channels
        .into_iter()
        .map(|(name, data)| AnyChannel::new(name.as_str(), FlatSamples::F32(data)))
        .collect();
    let layer = Layer::new(
        (width, height),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    let image = ::exr::image::Image::from_layer(layer);
    write_atomic(path, |w| {
        image.write().to_buffered(&mut *w).map_err(|source| OutputError::Exr {
            path: path.to_path_buf(),
            source,
        })
    })
}

/// The most texels an area-averaged map may have (a texel too small for the extent is an
/// error, not an allocation that fails).
pub const AREA_MAX_TEXELS: usize = 1 << 26;

/// An area-averaged map ([`Underwater::area_irradiance`]): the flux through each texel over
/// its area, spectral per texel, row 0 at the largest y.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaMap {
    /// Depth of the map's plane, metres below z = 0.
    pub depth: f32,
    /// Texel side, metres.
    pub texel: f32,
    /// The map's corner of smallest x and y, metres (multiples of the texel).
    pub min: Vec2,
    /// Texels along x and y.
    pub size: [usize; 2],
    /// E_h averaged over each texel, W m⁻² nm⁻¹: `e[(row * width + column) * bands + band]`.
    pub e: Vec<f32>,
}

/// A convex polygon of at most [`POLY`] corners (a triangle clipped by four lines has 7).
const POLY: usize = 8;

#[derive(Clone, Copy)]
struct Polygon {
    n: usize,
    p: [[f64; 2]; POLY],
}

impl Polygon {
    /// The part of the polygon where `side · (p[axis] − at) ≥ 0` (Sutherland–Hodgman).
    fn clip(&self, axis: usize, at: f64, side: f64) -> Polygon {
        let mut out = Polygon {
            n: 0,
            p: [[0.0; 2]; POLY],
        };
        let inside = |q: &[f64; 2]| side * (q[axis] - at) >= 0.0;
        for i in 0..self.n {
            let (a, b) = (self.p[i], self.p[(i + 1) % self.n]);
            let (ia, ib) = (inside(&a), inside(&b));
            if ia {
                out.push(a);
            }
            if ia != ib {
                let t = (at - a[axis]) / (b[axis] - a[axis]);
                let mut q = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                q[axis] = at;
                out.push(q);
            }
        }
        out
    }

    fn push(&mut self, q: [f64; 2]) {
        if self.n < POLY {
            self.p[self.n] = q;
            self.n += 1;
        }
    }

    /// Signed area and centroid.
    fn moments(&self) -> (f64, [f64; 2]) {
        let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for i in 0..self.n {
            let (p, q) = (self.p[i], self.p[(i + 1) % self.n]);
            let cross = p[0] * q[1] - q[0] * p[1];
            a += cross;
            cx += (p[0] + q[0]) * cross;
            cy += (p[1] + q[1]) * cross;
        }
        if a == 0.0 {
            return (0.0, [0.0; 2]);
        }
        (0.5 * a, [cx / (3.0 * a), cy / (3.0 * a)])
    }
}

/// Adds the flux of one cross-section (corners `p`, E_h `e[corner][band]` interpolated
/// linearly between them) through each texel of `grid` to `flux` (per texel and band).
fn deposit(flux: &mut [f64], grid: (&AreaMap, usize), p: [Vec2; 3], e: [&[f32]; 3]) {
    let (map, nb) = grid;
    let s = map.texel as f64;
    let q = p.map(|v| [v.x as f64 - map.min.x as f64, v.y as f64 - map.min.y as f64]);
    let det = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]);
    if det == 0.0 || !det.is_finite() {
        return; // no area, no flux
    }
    let tri = Polygon {
        n: 3,
        p: [q[0], q[1], q[2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]],
    };
    let [w, h] = map.size;
    let range = |axis: usize, n: usize| {
        let lo = q.iter().map(|v| v[axis]).fold(f64::INFINITY, f64::min);
        let hi = q.iter().map(|v| v[axis]).fold(f64::NEG_INFINITY, f64::max);
        (
            (lo / s).floor().max(0.0) as usize,
            ((hi / s).ceil().max(0.0) as usize).min(n),
        )
    };
    let ((x0, x1), (y0, y1)) = (range(0, w), range(1, h));
    for j in y0..y1 {
        let row = tri.clip(1, j as f64 * s, 1.0).clip(1, (j + 1) as f64 * s, -1.0);
        if row.n < 3 {
            continue;
        }
        for i in x0..x1 {
            let cell = row.clip(0, i as f64 * s, 1.0).clip(0, (i + 1) as f64 * s, -1.0);
            if cell.n < 3 {
                continue;
            }
            let (area, c) = cell.moments();
            if area == 0.0 {
                continue;
            }
            // Barycentric weights of the centroid: the linear interpolant's mean over the piece.
            let l1 = ((c[0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (c[1] - q[0][1])) / det;
            let l2 = ((q[1][0] - q[0][0]) * (c[1] - q[0][1]) - (c[0] - q[0][0]) * (q[1][1] - q[0][1])) / det;
            let l = [1.0 - l1 - l2, l1, l2];
            // GL row 0 at the smallest y → the map's row 0 at the largest.
            let at = ((h - 1 - j) * w + i) * nb;
            for (b, f) in flux[at..at + nb].iter_mut().enumerate() {
                let v: f64 = (0..3).map(|k| l[k] * e[k][b] as f64).sum();
                *f += area.abs() * v;
            }
        }
    }
}

fn band_name(nm: f32) -> String {
    format!("E_{nm:.1}nm")
}

impl Underwater {
    /// The horizontal irradiance maps of every sample plane, spectral per texel (row 0 at the
    /// largest y, see the module docs), and the extent and size they cover, at
    /// [`PLANE_TEXELS_PER_CELL`] texels a surface cell.
    pub fn plane_irradiance(&self, ctx: &Context) -> Result<PlaneMaps, crate::Error> {
        self.plane_irradiance_at(ctx, PLANE_TEXELS_PER_CELL)
    }

    /// [`Self::plane_irradiance`] at `texels_per_cell` texels along a surface cell. The texels
    /// point-sample the cross-sections: caustic lines finer than a texel (near a focus a
    /// cross-section is a sliver) are hit or missed, so cell averages of a coarse map alias.
    pub fn plane_irradiance_at(&self, ctx: &Context, texels_per_cell: usize) -> Result<PlaneMaps, crate::Error> {
        let (lo, hi) = plane_extent(self);
        let cell = (self.scene.surface.max - self.scene.surface.min)
            / Vec2::new(self.scene.surface.cells[0] as f32, self.scene.surface.cells[1] as f32);
        let texel = cell / texels_per_cell.max(1) as f32;
        let size = ((hi - lo) / texel).ceil();
        let (w, h) = (size.x.max(1.0) as usize, size.y.max(1.0) as usize);
        let hi = lo + Vec2::new(w as f32, h as f32) * texel;
        // (x, y) → NDC over [lo, hi], z → 0.
        let (c, half) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
        let m = Mat4::from_cols(
            Vec4::new(1.0 / half.x, 0.0, 0.0, 0.0),
            Vec4::new(0.0, 1.0 / half.y, 0.0, 0.0),
            Vec4::ZERO,
            Vec4::new(-c.x / half.x, -c.y / half.y, 0.0, 1.0),
        );
        let target = FloatTarget::new(ctx, "dump: sample-plane irradiance", w, h)?;
        let (vols, vc) = (&self.data.illumination.vols, &self.data.illumination.verts);
        let levels = vols.level_count();
        let nb = self.data.optics.bands.len();
        let mut maps = Vec::new();
        for k in 1..levels {
            let mut groups = Vec::new();
            for g in 0..vc.band_groups {
                let (mut pos, mut e) = (Vec::new(), Vec::new());
                for t in 0..vols.volume_count() {
                    for corner in 0..3 {
                        let v = (t * levels + k) * 3 + corner;
                        pos.extend_from_slice(&vc.positions[3 * v..3 * v + 3]);
                        let at = (v * vc.band_groups + g) * 4;
                        e.extend_from_slice(&vc.e_h[at..at + 4]);
                    }
                }
                let geo = Geometry::new(
                    ctx,
                    "cross-sections",
                    Primitive::Triangles,
                    &[(0, 3, &pos), (1, 4, &e)],
                    None,
                )?;
                self.passes.planes.run(ctx, &target, &geo, m)?;
                groups.push(target.read_rgba(ctx)?);
            }
            // GL rows bottom-up (row 0 at lo.y) → row 0 at the top (hi.y).
            let mut map = vec![0.0f32; w * h * nb];
            for y in 0..h {
                for x in 0..w {
                    for b in 0..nb {
                        map[(y * w + x) * nb + b] = groups[b / 4][((h - 1 - y) * w + x) * 4 + b % 4];
                    }
                }
            }
            maps.push(map);
        }
        Ok((maps, (lo, hi), [w, h]))
    }

    /// The area-averaged map at `depth` (a sample plane's, or any other below the surface)
    /// with square texels of `texel` metres (module docs, `--dump-area`).
    pub fn area_irradiance(&self, depth: f32, texel: f32) -> Result<AreaMap, crate::Error> {
        if !(texel.is_finite() && texel > 0.0) {
            return Err(crate::Error::Usage(format!(
                "--dump-texel {texel}: a texel must be > 0 metres"
            )));
        }
        if !(depth.is_finite() && depth > 0.0) {
            return Err(crate::Error::Usage(format!(
                "an area map at depth {depth} m: must be below the surface"
            )));
        }
        let vols = &self.data.illumination.vols;
        let bands = &self.data.optics.bands;
        let nb = bands.len();
        let planes = vols.planes();
        // A sample plane's cross-sections as the volumes hold them; at another depth, cut anew.
        let level = planes.iter().position(|&d| d == depth).map(|k| k + 1);
        let nv = (0..vols.volume_count())
            .flat_map(|t| vols.volume_triangle(t))
            .max()
            .map_or(0, |v| v as usize + 1);
        let cut: Vec<(Vec2, f32)> = match level {
            Some(_) => Vec::new(),
            None => (0..nv)
                .map(|v| {
                    let (p, r) = (vols.level_position(v, 0), vols.ray_direction(v));
                    // Ray p + t r meets z = −d at t = (−d − p.z) / r.z (|r| = 1: t = path length).
                    let t = (-depth - p.z) / r.z;
                    ((p + t * r).truncate(), t.max(0.0))
                })
                .collect(),
        };
        let corner_at = |v: usize| match level {
            Some(k) => vols.level_position(v, k).truncate(),
            None => cut[v].0,
        };
        // The map's extent: every cross-section at this depth, on texel edges from the origin.
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for v in 0..nv {
            lo = lo.min(corner_at(v));
            hi = hi.max(corner_at(v));
        }
        let i0 = (lo / texel).floor();
        let i1 = (hi / texel).ceil().max(i0 + 1.0);
        let (w, h) = ((i1.x - i0.x) as usize, (i1.y - i0.y) as usize);
        if !(i0.is_finite() && i1.is_finite()) || w.saturating_mul(h) > AREA_MAX_TEXELS {
            return Err(crate::Error::Usage(format!(
                "--dump-texel {texel}: the map at {depth} m would be {w} × {h} texels (at most {AREA_MAX_TEXELS}); give a larger texel"
            )));
        }
        let mut map = AreaMap {
            depth,
            texel,
            min: i0 * texel,
            size: [w, h],
            e: Vec::new(),
        };
        let mut flux = vec![0.0f64; w * h * nb];
        let mut corner_e = [vec![0.0f32; nb], vec![0.0f32; nb], vec![0.0f32; nb]];
        for t in 0..vols.volume_count() {
            let tri = vols.volume_triangle(t).map(|v| v as usize);
            let area = match level {
                Some(k) => vols.effective_area(t, k),
                None => {
                    let [a, b, c] = tri.map(|v| cut[v].0);
                    let signed = 0.5 * (b - a).perp_dot(c - a);
                    crate::illumination::clamp_area(signed, vols.signed_area(t, 0))
                }
            };
            for (corner, ce) in corner_e.iter_mut().enumerate() {
                for (b, x) in ce.iter_mut().enumerate() {
                    *x = match level {
                        Some(k) => vols.e_h(t, k, corner, b),
                        None => {
                            let v = tri[corner];
                            let att = (-bands[b].c * cut[v].1).exp(); // Beer–Lambert e^{−c l}
                            vols.flux(t, b) * vols.transmittance(v, b) * att / area
                        }
                    };
                }
            }
            let p = tri.map(corner_at);
            deposit(&mut flux, (&map, nb), p, [&corner_e[0], &corner_e[1], &corner_e[2]]);
        }
        let texel_area = texel as f64 * texel as f64;
        map.e = flux.iter().map(|f| (f / texel_area) as f32).collect();
        Ok(map)
    }

    /// `--dump-area`: the area-averaged maps of every sample plane and of the floor's plane
    /// (module docs) into `dir`, texels of `texel` metres (None: a quarter of a surface cell).
    pub fn dump_area_average(&self, dir: &Path, texel: Option<f32>) -> Result<(), crate::Error> {
        let s = &self.scene.surface;
        let cell = (s.max - s.min) / Vec2::new(s.cells[0] as f32, s.cells[1] as f32);
        let texel = texel.unwrap_or(cell.x.min(cell.y) / PLANE_TEXELS_PER_CELL as f32);
        let planes = self.data.illumination.vols.planes().to_vec();
        let floor = match self.scene.bottom {
            crate::scene::Bottom::Constant { depth, .. } => Some(depth),
            _ => None,
        };
        let floor_on_plane = floor.and_then(|d| planes.iter().position(|&p| (p - d).abs() <= 1e-6 * d).map(|k| k + 1));
        let mut jobs: Vec<(String, f32)> = planes
            .iter()
            .enumerate()
            .map(|(k, &d)| (format!("area_plane_{:02}.exr", k + 1), d))
            .collect();
        if let (Some(d), None) = (floor, floor_on_plane) {
            jobs.push(("area_floor.exr".into(), d));
        }
        let nb = self.data.optics.bands.len();
        let mut maps = Vec::new();
        for (file, depth) in jobs {
            let m = self.area_irradiance(depth, texel)?;
            let [w, h] = m.size;
            let channels = (0..nb)
                .map(|b| {
                    let name = band_name(self.scene.bands.centres[b]);
                    (name, (0..w * h).map(|i| m.e[i * nb + b]).collect())
                })
                .collect();
            write_channels(&dir.join(&file), w, h, channels)?;
            maps.push(AreaInfo {
                file,
                depth,
                min: m.min.to_array(),
                max: (m.min + Vec2::new(w as f32, h as f32) * texel).to_array(),
                width: w,
                height: h,
            });
        }
        let info = AreaMapsInfo {
            texel,
            maps,
            floor_depth: floor,
            floor_on_plane,
            bands_nm: self.scene.bands.centres.clone(),
            units: "E_h: the flux through each texel over its area, W m^-2 nm^-1; positions metres; row 0 at max y",
        };
        write_json(&dir.join("area.json"), &info)?;
        Ok(())
    }

    /// `--dump-caustics DIR` (module docs).
    pub fn dump_caustics(&self, ctx: &Context, dir: &Path) -> Result<(), crate::Error> {
        let nb = self.data.optics.bands.len();
        let split = |data: &[f32], n: usize| -> Vec<(String, Vec<f32>)> {
            (0..nb)
                .map(|b| {
                    let name = band_name(self.scene.bands.centres[b]);
                    (name, (0..n).map(|i| data[i * nb + b]).collect())
                })
                .collect()
        };
        let (maps, (lo, hi), [w, h]) = self.plane_irradiance(ctx)?;
        for (k, m) in maps.iter().enumerate() {
            write_channels(&dir.join(format!("plane_{:02}.exr", k + 1)), w, h, split(m, w * h))?;
        }
        let info = PlanesInfo {
            min: lo.to_array(),
            max: hi.to_array(),
            width: w,
            height: h,
            texel: ((hi - lo) / Vec2::new(w as f32, h as f32)).to_array(),
            depths: self.data.illumination.vols.planes().to_vec(),
            bands_nm: self.scene.bands.centres.clone(),
            units: "E_h: horizontal irradiance, W m^-2 nm^-1; positions metres; row 0 at max y",
        };
        write_json(&dir.join("planes.json"), &info)?;
        // The objects: the caustic pass's irradiance and the G-buffer's distances.
        let caustics = Parts {
            ambient: false,
            caustics: true,
            shafts: false,
        };
        let (_, irradiance) = self.render_parts(ctx, caustics)?;
        let (sw, sh) = (self.scene.image.width, self.scene.image.height);
        let g = self.data.targets.gbuffer.read_rgba(ctx)?;
        let cam = &self.scene.camera;
        let mut ch = split(&irradiance, sw * sh);
        let mut xyz = [vec![0.0f32; sw * sh], vec![0.0f32; sw * sh], vec![0.0f32; sw * sh]];
        let mut covered = vec![0.0f32; sw * sh];
        for y in 0..sh {
            for x in 0..sw {
                let t = g[((sh - 1 - y) * sw + x) * 4 + 3];
                if t > 0.0 {
                    let (o, d) = cam.ray(x as f32, y as f32, sw, sh);
                    let p: Vec3 = o + d * t;
                    let i = y * sw + x;
                    for (a, v) in xyz.iter_mut().zip(p.to_array()) {
                        a[i] = v;
                    }
                    covered[i] = 1.0;
                }
            }
        }
        let [px, py, pz] = xyz;
        ch.extend([
            ("X".to_string(), px),
            ("Y".to_string(), py),
            ("Z".to_string(), pz),
            ("covered".to_string(), covered),
        ]);
        write_channels(&dir.join("objects.exr"), sw, sh, ch)?;
        Ok(())
    }
}
