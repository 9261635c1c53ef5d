//! Writing and comparing rendered images.
//!
//! * [`Image`] — a linear-light RGB float image, row 0 at the top. For renders the
//!   values are radiance in linear sRGB (Rec. 709) primaries, in the document's
//!   units "W m⁻² sr⁻¹, luminous-weighted".
//! * [`write_png`] / [`to_srgb8`] — display mapping
//!   `pixel = quantise8(srgb_oetf(tonemap(exposure · L)))`, see [`Display`].
//! * [`write_exr`] / [`read_exr`] — lossless 32-bit float OpenEXR.
//! * [`write_json`] — pretty-printed JSON (metadata, statistics); [`print_json`] the same on
//!   stdout.
//! * [`diff`] — error statistics and heat maps against a reference image.
//!
//! Every writer goes through [`write_atomic`]: the data is written to a
//! temporary file in the destination directory and renamed into place, so a
//! failed write never leaves a partial (or a half-updated) output file. A
//! [`Batch`] does the same for several files that must appear together.

pub mod diff;
pub mod exr;
pub mod image;
pub mod json;
pub mod png;

mod atomic;

use std::path::PathBuf;

pub use self::atomic::{remove_temporaries, write_atomic, Batch};
pub use self::diff::{compare, compare_displayed, heatmap, heatmap_with_scale, DiffStats, GLINT_CLAMP};
pub use self::exr::{read_exr, read_exr_layer, write_exr};
pub use self::image::{luminance, Image};
pub use self::json::{print_json, write_json};
pub use self::png::{
    read_png_rgb8, srgb_eotf, srgb_oetf, to_srgb8, tonemap, write_png, write_png_rgb8, Display, ToneMap,
};

/// Errors of the output module. Every variant that concerns a file names it.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating, writing, flushing, renaming or opening a file failed.
    #[error("I/O error on '{}': {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// PNG encoding or decoding failed.
    #[error("PNG error for '{}': {source}", path.display())]
    Png {
        /// The file.
        path: PathBuf,
        /// The encoder's or decoder's error.
        #[source]
        source: ::image::ImageError,
    },
    /// OpenEXR encoding or decoding failed.
    #[error("OpenEXR error for '{}': {source}", path.display())]
    Exr {
        /// The file.
        path: PathBuf,
        /// The encoder's or decoder's error.
        #[source]
        source: ::exr::error::Error,
    },
    /// JSON serialisation failed.
    #[error("JSON error for '{}': {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The serialiser's error.
        #[source]
        source: serde_json::Error,
    },
    /// Two images that must have the same size do not.
    #[error(
        "image size mismatch: {}x{} vs reference {}x{}",
        found.0, found.1, expected.0, expected.1
    )]
    SizeMismatch {
        /// (width, height) of the reference / expected image.
        expected: (usize, usize),
        /// (width, height) of the image that was given.
        found: (usize, usize),
    },
    /// A raw pixel buffer has the wrong length for its stated size.
    #[error(
        "pixel buffer for '{}' has {found} bytes, expected {expected} ({width}x{height} RGB8)",
        path.display()
    )]
    BufferLength {
        /// The file it was to be written to.
        path: PathBuf,
        /// Stated width, pixels.
        width: usize,
        /// Stated height, pixels.
        height: usize,
        /// Bytes the size needs (width × height × 3).
        expected: usize,
        /// Bytes given.
        found: usize,
    },
}
