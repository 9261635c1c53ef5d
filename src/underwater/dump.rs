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
