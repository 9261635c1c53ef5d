//! Lossless linear float images as OpenEXR.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use ::exr::prelude::{
    read, AnyChannel, AnyChannels, Encoding, FlatSamples, Layer, LayerAttributes, ReadChannels, ReadLayers, SmallVec,
    SpecificChannels, Text, Vec2, WritableImage,
};

use super::image::Image;
#[cfg(doc)]
use super::write_atomic;
use super::{Batch, OutputError};

fn exr_err(path: &Path, source: ::exr::error::Error) -> OutputError {
    OutputError::Exr {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `image` as a single-layer OpenEXR file with 32-bit float `R`, `G`,
/// `B` channels holding the linear values unchanged (ZIP compression,
/// lossless; row 0 at the top). Atomic: see [`write_atomic`].
/// A 0-pixel image cannot be written (OpenEXR error).
pub fn write_exr(path: &Path, image: &Image) -> Result<(), OutputError> {
    let mut batch = Batch::new();
    batch.exr(path, image)?;
    batch.commit()
}

impl Batch {
    /// [`write_exr`] into the batch.
    pub fn exr(&mut self, path: &Path, image: &Image) -> Result<(), OutputError> {
        let width = image.width;
        let pixels = &image.pixels;
        let channels = SpecificChannels::rgb(|pos: Vec2<usize>| {
            let p = pixels[pos.y() * width + pos.x()];
            (p[0], p[1], p[2])
        });
        let layer = Layer::new(
            (image.width, image.height),
            LayerAttributes::default(),
            Encoding::SMALL_LOSSLESS,
            channels,
        );
        let exr_image = ::exr::image::Image::from_layer(layer);
        self.file(path, |w| {
            exr_image.write().to_buffered(&mut *w).map_err(|e| exr_err(path, e))
        })
    }
}

impl Batch {
    /// `image` as the main `R`, `G`, `B` channels and each of `layers` as its own named
    /// layer, channels `NAME.R`, `NAME.G`, `NAME.B` (OpenEXR's layer naming), in one part
    /// (32-bit float, ZIP, lossless). [`read_exr`] reads the main channels; [`read_exr_layer`]
    /// a layer. Every layer must have the image's size.
    pub fn exr_with_layers(
        &mut self,
        path: &Path,
        image: &Image,
        layers: &[(&str, &Image)],
    ) -> Result<(), OutputError> {
        let mut channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
        for (prefix, img) in std::iter::once(("", image)).chain(layers.iter().copied()) {
            assert_eq!(
                (img.width, img.height),
                (image.width, image.height),
                "EXR layer `{prefix}`: every layer has the image's size"
            );
            for (c, name) in ["R", "G", "B"].into_iter().enumerate() {
                let full = if prefix.is_empty() {
                    name.to_string()
                } else {
                    format!("{prefix}.{name}")
                };
                let samples = img.pixels.iter().map(|p| p[c]).collect();
                channels.push(AnyChannel::new(Text::from(full.as_str()), FlatSamples::F32(samples)));
            }
        }
        let layer = Layer::new(
            (image.width, image.height),
            LayerAttributes::default(),
            Encoding::SMALL_LOSSLESS,
            AnyChannels::sort(channels),
        );
        let exr_image = ::exr::image::Image::from_layer(layer);
        self.file(path, |w| {
            exr_image.write().to_buffered(&mut *w).map_err(|e| exr_err(path, e))
        })
    }
}

/// `path` opened for reading, or the error naming it.
fn open(path: &Path) -> Result<File, OutputError> {
    File::open(path).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads the layer `name` (channels `name.R`, `name.G`, `name.B`, as
/// [`Batch::exr_with_layers`] writes them) of the first part, as f32. Row 0 at the top.
pub fn read_exr_layer(path: &Path, name: &str) -> Result<Image, OutputError> {
    let file = open(path)?;
    let result = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(BufReader::new(file))
        .map_err(|e| exr_err(path, e))?;
    let layer = &result.layer_data;
    let (w, h) = (layer.size.width(), layer.size.height());
    let mut img = Image::new(w, h);
    for (c, channel) in ["R", "G", "B"].into_iter().enumerate() {
        let full = format!("{name}.{channel}");
        let found = layer
            .channel_data
            .list
            .iter()
            .find(|ch| ch.name == *full.as_str())
            .ok_or_else(|| {
                exr_err(
                    path,
                    ::exr::error::Error::Invalid(format!("no channel `{full}` (layer `{name}`)").into()),
                )
            })?;
        for i in 0..w * h {
            img.pixels[i][c] = found.sample_data.value_by_flat_index(i).to_f32();
        }
    }
    Ok(img)
}

/// Reads the `R`, `G`, `B` channels (f16, f32 or u32 samples, converted to
/// f32) of the first layer that has them, at the largest resolution level.
/// Other channels (e.g. alpha) are ignored. Row 0 at the top.
pub fn read_exr(path: &Path) -> Result<Image, OutputError> {
    let file = open(path)?;
    let result = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgb_channels(
            |size: Vec2<usize>, _| Image::new(size.width(), size.height()),
            |img: &mut Image, pos: Vec2<usize>, (r, g, b): (f32, f32, f32)| {
                img.set(pos.x(), pos.y(), [r, g, b]);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(BufReader::new(file))
        .map_err(|e| exr_err(path, e))?;
    Ok(result.layer_data.channel_data.pixels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;

    #[test]
    fn exr_round_trip_is_exact() {
        let dir = scratch_dir("exr");
        let path = dir.join("radiance.exr");
        let specials = [
            [0.0, 1.0, 0.5],
            [1234.5678, 65504.0, 1.0e6],           // HDR, beyond f16 range too
            [1.0e-30, f32::MIN_POSITIVE, 1.0e-42], // tiny, min normal, subnormal
            [-0.25, 3.0e38, 0.1],                  // negative and huge
        ];
        let img = Image::from_fn(37, 19, |x, y| {
            if y == 0 && x < specials.len() {
                specials[x]
            } else {
                let t = (x * 19 + y) as f32;
                [t * 0.013, (t * 0.7).sin() * 100.0, 1.0 / (t + 1.0)]
            }
        });
        write_exr(&path, &img).unwrap();
        let back = read_exr(&path).unwrap();
        assert_eq!((back.width, back.height), (37, 19));
        for (a, b) in img.pixels.iter().zip(&back.pixels) {
            for c in 0..3 {
                assert_eq!(a[c].to_bits(), b[c].to_bits(), "{a:?} vs {b:?}");
            }
        }
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn read_exr_reads_f16_rgba_files() {
        use ::exr::prelude::f16;
        let dir = scratch_dir("exr-f16");
        let path = dir.join("half.exr");
        ::exr::prelude::write_rgba_file(&path, 4, 3, |x, y| {
            (
                f16::from_f32(x as f32),
                f16::from_f32(y as f32 * 0.5),
                f16::from_f32(2.0),
                f16::from_f32(1.0),
            )
        })
        .unwrap();
        let img = read_exr(&path).unwrap();
        assert_eq!((img.width, img.height), (4, 3));
        assert_eq!(img.get(3, 2), [3.0, 1.0, 2.0]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn read_exr_missing_file_names_path() {
        let path = Path::new("/nonexistent/waterlight/missing-radiance.exr");
        let err = read_exr(path).unwrap_err();
        assert!(matches!(err, OutputError::Io { .. }));
        assert!(err.to_string().contains("missing-radiance.exr"), "{err}");
    }

    #[test]
    fn read_exr_garbage_names_path() {
        let dir = scratch_dir("exr-garbage");
        let path = dir.join("garbage.exr");
        std::fs::write(&path, b"this is not an exr file").unwrap();
        let err = read_exr(&path).unwrap_err();
        assert!(matches!(err, OutputError::Exr { .. }));
        assert!(err.to_string().contains("garbage.exr"), "{err}");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
