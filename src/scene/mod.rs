//! Scenes: TOML files (see the README for every field with its unit), validated into typed
//! values, and the named presets in `assets/scenes/`.
//!
//! Errors name the file, the key and what was expected (pbrt's unused-parameter check is the
//! model): unknown keys are rejected by serde's `deny_unknown_fields`, and every number is
//! range-checked here.
mod bottom;
mod build;
mod build_bottom;
mod build_parts;
pub mod camera;
mod check;
pub mod geometry;
pub mod lighting;
mod load;
pub mod models;
mod overrides;
pub mod presets;
mod raw;

use std::path::Path;

use glam::{Vec2, Vec3};
use thiserror::Error;

use crate::optics::spectrum::Bands;
use crate::optics::water::WaterModel;
use crate::output::ToneMap;
use crate::surface::HeightField;

pub use bottom::{Albedo, Bottom, BottomPattern, DepthGrid};
pub use build::MAX_RIPPLE_UPDATES;
pub use camera::{Camera, Projection};
pub use load::Loaded;
pub use overrides::Override;

/// Why a scene was refused: each variant names the file (or `--size`, or the preset).
#[derive(Debug, Error)]
pub enum SceneError {
    /// The TOML does not parse, or a key is unknown or of the wrong type.
    #[error("{file}: {message}")]
    Parse {
        /// The scene file, or the preset and its file.
        file: String,
        /// Where (line, column, key) and what is wrong.
        message: String,
    },
    /// A value out of its range.
    #[error("{file}: key `{key}`: expected {expected}, found {found}")]
    Invalid {
        /// The scene file, or the preset and its file, or `--size`.
        file: String,
        /// The dotted key, `camera.fov_deg`.
        key: String,
        /// What the key takes.
        expected: String,
        /// What it was given.
        found: String,
    },
    /// A file (the scene, an OBJ model, a height-map PNG) cannot be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// Neither a preset nor an existing file: the name given, and the presets' names
    /// (comma-separated).
    #[error("no preset or scene file named `{0}`; presets: {1}")]
    NotFound(String, String),
    /// The error of a value set from the command line (`-D key=value`): the message the value
    /// would get in the file, its `file` naming the scene and the override.
    #[error(transparent)]
    Override(Box<SceneError>),
}

/// Output image settings (`[image]`).
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSettings {
    /// Pixels across, 1..=[`MAX_IMAGE_SIDE`].
    pub width: usize,
    /// Pixels down, 1..=[`MAX_IMAGE_SIDE`].
    pub height: usize,
    /// Display exposure (PNG only): pixel = tonemap(exposure · radiance).
    pub exposure: f32,
    /// Tone map (PNG only), after exposure: clamp or Reinhard on luminance.
    pub tonemap: ToneMap,
    /// Reinhard white point (after exposure).
    pub white: f32,
}

impl ImageSettings {
    /// The display mapping a PNG of this scene is written with (exposure, tone map, white).
    pub fn display(&self) -> crate::output::Display {
        crate::output::Display {
            exposure: self.exposure,
            tonemap: self.tonemap,
            white: self.white,
        }
    }
}

/// The sun: a distant disc of angular radius `optics::sky::SUN_ANGULAR_RADIUS`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sun {
    /// Radians from the zenith.
    pub zenith: f32,
    /// Radians from +x toward +y.
    pub azimuth: f32,
    /// Spectral irradiance at 560 nm on a plane perpendicular to the rays, W m⁻² nm⁻¹; the
    /// spectrum follows D65 (`optics::sky::sun_irradiance`). 0 turns the sun off.
    pub irradiance: f32,
}

/// The sky above the water (`[sky]`), as seen from the scene and lighting the water.
#[derive(Clone, Debug, PartialEq)]
pub enum Sky {
    /// No sky: black above the horizon (the sun alone lights the scene).
    None,
    /// Preetham et al. (1999) by turbidity, times `scale`.
    Preetham {
        /// Atmospheric turbidity, 1.7..10 (2 clear, 10 hazy).
        turbidity: f32,
        /// Factor on the Preetham spectral radiance (dimensionless).
        scale: f32,
    },
    /// The same spectral radiance (W m⁻² sr⁻¹ nm⁻¹, at 560 nm, D65-shaped) from every
    /// direction above the horizon — for analytic tests.
    Uniform {
        /// Spectral radiance at 560 nm, W m⁻² sr⁻¹ nm⁻¹.
        radiance: f32,
    },
}

/// The water body (`[water]`): its inherent optical properties and refractive index.
#[derive(Clone, Debug, PartialEq)]
pub struct Water {
    /// Absorption, scattering and phase function by wavelength (Jerlov type, pure, custom).
    pub model: WaterModel,
    /// Constant refractive index; None = Quan & Fry (1995) by wavelength.
    pub index: Option<f32>,
}

impl Water {
    /// Refractive index of the water at `lambda_nm` (nm): the constant if the scene gives
    /// one, else Quan & Fry (1995) at 35 PSU, 20 °C.
    pub fn index(&self, lambda_nm: f32) -> f32 {
        self.index
            .unwrap_or_else(|| crate::optics::index::water_index(lambda_nm))
    }
}

/// The surface: a height field sampled on a grid mesh over [min, max] at time `time`.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceSpec {
    /// The height field: flat, sum of sines, FFT ocean or simulated ripples.
    pub field: HeightField,
    /// The grid mesh's corner of least x and y, metres; beyond the grid the sea is the plane
    /// z = 0.
    pub min: Vec2,
    /// The grid mesh's corner of greatest x and y, metres.
    pub max: Vec2,
    /// Grid cells in x and y (two triangles each).
    pub cells: [usize; 2],
    /// Time of the frame, seconds.
    pub time: f32,
    /// Slope variance σ² of facets smaller than a grid cell (Gaussian, Cox–Munk style), which
    /// spread the sun's reflection into glitter; 0 = a mirror that reflects the sun's disc.
    pub slope_variance: f32,
    /// `kind = "ripples"`: the damped wave equation's parameters (the heights come from
    /// simulating it up to the frame, `surface::ripples`); None for the other kinds.
    pub ripples: Option<RippleSpec>,
}

/// `[surface.ripples]`: h_tt = c² ∇²h − γ h_t on the surface grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RippleSpec {
    /// Wave speed c, m/s (default 0.3).
    pub wave_speed: f32,
    /// Damping γ, s⁻¹ (default 0.5).
    pub damping: f32,
}

/// `[animation]`: frame rate and length, and an object dropped into the water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationSpec {
    /// Frames per second (default 30); frame k is at t = k / fps.
    pub fps: f32,
    /// Frames of the whole animation (default 120), what `--frames` defaults to.
    pub frames: usize,
    /// An object dropped into `ripples` water (`[animation.drop]`), if any.
    pub drop: Option<DropSpec>,
}

/// `[animation.drop]`: object `object` falls from `height` metres above its position (where it
/// comes to rest), entering the water and exciting the ripples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropSpec {
    /// Index of the dropped object in [`Scene::objects`].
    pub object: usize,
    /// Metres above its position (where it comes to rest) that it falls from.
    pub height: f32,
    /// Relaxation rate of the sinking speed once in the water, s⁻¹ (default 6).
    pub water_drag: f32,
}

/// Parameters of §5 (`[surface_caustics]`), with their defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceCausticsParams {
    /// Slabs under the mean surface cutting the objects into sliced object images (default 12).
    pub planes: usize,
    /// Their thickness Δ, metres (default 0.05): slab k spans depths [kΔ, (k+1)Δ] between two
    /// sample planes, where the illumination volumes are cut (its caustic is the two planes'
    /// interpolated in depth).
    pub spacing: f32,
    /// Texels per side of a sliced object image (default 256).
    pub slice_size: usize,
    /// Texels per side of the floor's caustic target (default 1024), over the surface's extent.
    pub floor_size: usize,
    /// Vertical slabs cutting the parts above the water, for their reflection (default 16).
    pub reflection_planes: usize,
    /// Planes of the reflected illumination volumes above the water (default 8) and their
    /// spacing, metres (default 0.1), for reflective caustics.
    pub reflected_planes: usize,
    /// Spacing of the reflected illumination volumes' planes, metres (default 0.1).
    pub reflected_spacing: f32,
    /// Shadow-map resolution (default 1024).
    pub shadow_map: usize,
}

/// Which of the methods renders the scene (`pipeline = …` in the file).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PipelineKind {
    /// The foundation view from above: reflection and the refracted floor (`above_water`).
    Surface,
    /// §3: sea colour with single and second-order scattering (`sea_colour`).
    SeaColour,
    /// §4: under water — light shafts and caustics on objects (`underwater`).
    Underwater,
    /// §5: caustics seen from above — sliced object images, refraction mapping, reflective
    /// caustics and reflections (`surface_caustics`).
    SurfaceCaustics,
}

/// A validated scene: every number in range, in the units its field names (metres, radians,
/// nm, W m⁻² nm⁻¹, W m⁻² sr⁻¹ nm⁻¹). Made by [`Scene::load`], [`Scene::from_file`] or
/// [`Scene::from_toml`].
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The scene's name (`name = …`; a preset's file stem).
    pub name: String,
    /// One line for `waterlight list`.
    pub description: String,
    /// Which method renders it (`pipeline = …`).
    pub pipeline: PipelineKind,
    /// The method as the thesis publishes it, or corrected (`method = …`).
    pub method: Method,
    /// Image size and display mapping (`[image]`).
    pub image: ImageSettings,
    /// The camera (`[camera]`), above or below the water.
    pub camera: Camera,
    /// The sun (`[sun]`).
    pub sun: Sun,
    /// The sky (`[sky]`).
    pub sky: Sky,
    /// The water's optical properties (`[water]`).
    pub water: Water,
    /// The water surface (`[surface]`).
    pub surface: SurfaceSpec,
    /// The bottom (`[bottom]`).
    pub bottom: Bottom,
    /// The wavelength bands rendered (`[spectrum]`), nm.
    pub bands: Bands,
    /// §3's parameters (`[sea_colour]`).
    pub sea_colour: SeaColourParams,
    /// §4's parameters (`[underwater]`).
    pub underwater: UnderwaterParams,
    /// §5's parameters (`[surface_caustics]`).
    pub surface_caustics: SurfaceCausticsParams,
    /// Frame rate, length and a dropped object (`[animation]`), if the scene animates.
    pub animation: Option<AnimationSpec>,
    /// Objects in the scene (OBJ models, or the Utah teapot from Newell's patches).
    pub objects: Vec<ObjectSpec>,
}

/// Which form of the section's method renders a scene (`method = …`, `--method`).
///
/// Every pass runs in both; `Corrected` changes only the steps where the published method
/// departs from the physics (README, "The thesis and the corrected method"). A finer switch
/// (`underwater.phase_at`) defaults to its method's choice; set against it, the scene loads with
/// a warning that it is neither method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Every step as the thesis publishes it (default).
    #[default]
    Thesis,
    /// The thesis's passes with every departure that brings them to the reference.
    Corrected,
}

impl Method {
    /// Both, thesis first.
    pub const ALL: [Method; 2] = [Method::Thesis, Method::Corrected];

    /// The name a scene file and `--method` use.
    pub fn name(self) -> &'static str {
        match self {
            Method::Thesis => "thesis",
            Method::Corrected => "corrected",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Parameters of §4 (`[underwater]`), with their defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct UnderwaterParams {
    /// Sample planes cutting the illumination volumes into sub-volumes (default 24).
    pub planes: usize,
    /// Their spacing, metres (default 0.5); plane k at depth (k + 1) · spacing.
    pub spacing: f32,
    /// Shadow-map resolution (default 1024).
    pub shadow_map: usize,
    /// §4.1: where the shafts' phase function β(α) is evaluated (default: at the vertices in
    /// the thesis method, per fragment in the corrected one).
    pub phase_at: PhaseAt,
}

/// Where the light shafts evaluate the volume scattering function β(α) (`underwater.phase_at`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhaseAt {
    /// Per pixel from its viewing direction and the volume's mean beam direction, times the
    /// interpolated E_⊥ e^{−c l} V (exact along a chord for the mean direction; the corrected
    /// method's).
    Fragment,
    /// At the tetrahedron vertices, interpolated with the rest: the thesis's §4.1 as published
    /// (too bright near the forward peak of a strongly peaked β).
    Vertex,
}

/// An object placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectSpec {
    /// A preset model name (`teapot`, `lion`) or an OBJ path (relative to the scene file).
    pub model: String,
    /// Where the model's origin goes, metres.
    pub position: Vec3,
    /// Uniform scale from model units to metres.
    pub scale: f32,
    /// Rotations about x, then y, then z, radians.
    pub rotation: Vec3,
    /// Lambertian albedo.
    pub albedo: f32,
    /// The albedo of the part under the mean surface z = 0, where it differs (a hull's
    /// antifouling; the matched comparison of §5 dims only the submerged part with it): the
    /// mesh is cut at z = 0 so that no triangle spans both albedos.
    pub albedo_below_water: Option<f32>,
}

/// Parameters of §3's scattering maps (`[sea_colour]`), with their defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct SeaColourParams {
    /// Number of sample planes K (default 32).
    pub planes: usize,
    /// Spacing Δz of the sample planes, metres (default 0.5); plane k is at depth (k + ½) Δz.
    pub spacing: f32,
    /// Polar sample directions of the second-order integral, n_d = n_theta × n_phi directions
    /// in all (default 8).
    pub n_theta: usize,
    /// Azimuthal sample directions of the second-order integral (default 16).
    pub n_phi: usize,
    /// Polar sky beams: the sky is split into sky_theta × sky_phi beams (default 4).
    pub sky_theta: usize,
    /// Azimuthal sky beams (default 8).
    pub sky_phi: usize,
    /// Resolution of the |P_k Q_P| distance table over each sample plane (default 32²).
    pub table_grid: usize,
    /// Entries of the luminance table over path length (default 32).
    pub table_lengths: usize,
    /// The maps' sample points are every `map_stride`-th surface grid vertex (default 1);
    /// the scattered light varies far more slowly than the surface normals.
    pub map_stride: usize,
}

/// The largest image side, pixels: larger ones are refused as absurd.
pub const MAX_IMAGE_SIDE: usize = 16384;

/// The narrowest surface cell a scene may ask for, metres: below it the mesh is degenerate in
/// 32-bit floats (its facets' areas and the illumination volumes' sizes vanish).
pub const MIN_SURFACE_CELL: f32 = 1e-3;

/// Where and why TOML text did not parse into a scene.
struct ParseFailure {
    /// Line and column (1-based) of the error's start, if known.
    at: Option<(usize, usize)>,
    /// The dotted key assigned on that line ([`key_at`]).
    key: Option<String>,
    /// What is wrong.
    message: String,
}

impl ParseFailure {
    /// `line L, column C: key `k`: message`, without the line and column unless `lines`.
    fn describe(&self, lines: bool) -> String {
        let mut s = String::new();
        if let (true, Some((line, col))) = (lines, self.at) {
            s.push_str(&format!("line {line}, column {col}: "));
        }
        if let Some(key) = &self.key {
            s.push_str(&format!("key `{key}`: "));
        }
        s + &self.message
    }
}

/// TOML text → `T` (the raw scene, or a plain table), with where it fails.
fn parse_text<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ParseFailure> {
    toml::from_str(text).map_err(|e| {
        let at = e.span().map(|s| {
            let before = &text[..s.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            (line, col)
        });
        ParseFailure {
            at,
            key: at.and_then(|(line, _)| key_at(text, line)),
            message: e.message().trim().to_string(),
        }
    })
}

/// TOML text → `T`, with errors as `file: line L, column C: key `k`: message`.
fn parse<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, SceneError> {
    parse_text(text).map_err(|f| SceneError::Parse {
        file: file.to_string(),
        message: f.describe(true),
    })
}

/// The dotted key assigned on a line (1-based) of a scene file, under its table header:
/// `camera.position` for `position = [0, -14, 6, nan]` in `[camera]`. None for a header or
/// a continuation line.
fn key_at(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let (key, _) = lines.get(line - 1)?.split_once('=')?;
    let key = key.trim();
    if key.is_empty() || key.starts_with('[') || key.starts_with('#') {
        return None;
    }
    let table = lines[..line - 1].iter().rev().find_map(|l| {
        let l = l.trim();
        l.starts_with('[').then(|| {
            l.trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string()
        })
    });
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}

impl Scene {
    /// Parses and validates TOML text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Scene, SceneError> {
        Ok(load::read(text, file, None, &[])?.scene)
    }

    /// Reads a scene file; OBJ paths in it are relative to its folder.
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        Ok(load::read_file(path, &[])?.scene)
    }

    /// A preset name (see `waterlight list`) or a path to a scene file.
    pub fn load(name_or_path: &str) -> Result<Scene, SceneError> {
        Ok(Scene::load_with(name_or_path, &[])?.scene)
    }

    /// A preset name or a scene file, with `overrides` (`-D key=value`) set in its TOML before
    /// validation, in their order; with the scene, the TOML it was read as ([`Loaded`]).
    pub fn load_with(name_or_path: &str, overrides: &[Override]) -> Result<Loaded, SceneError> {
        if let Some(p) = presets::find(name_or_path) {
            let file = format!("preset `{}` (assets/scenes/{}.toml)", p.name, p.name);
            return load::read(p.toml, &file, None, overrides);
        }
        let path = Path::new(name_or_path);
        if path.exists() {
            return load::read_file(path, overrides);
        }
        Err(SceneError::NotFound(
            name_or_path.to_string(),
            presets::names().join(", "),
        ))
    }

    /// Overrides the image size (`--size WxH`), with the same range check as the file.
    pub fn set_size(&mut self, width: usize, height: usize) -> Result<(), SceneError> {
        for (k, v) in [("width", width), ("height", height)] {
            if v == 0 || v > MAX_IMAGE_SIDE {
                return Err(SceneError::Invalid {
                    file: "--size".into(),
                    key: format!("image.{k}"),
                    expected: format!("an integer in 1..={MAX_IMAGE_SIDE}"),
                    found: v.to_string(),
                });
            }
        }
        self.image.width = width;
        self.image.height = height;
        Ok(())
    }
}
