//! The `waterlight` commands. `main.rs` parses arguments into [`Cli`] and calls `run`.
use std::path::PathBuf;

use clap::{Parser, Subcommand};
use serde::Serialize;

use crate::gl::{BackendChoice, Profile};
use crate::kit::PassTime;
use crate::output;
use crate::scene::{Override, Scene, SceneError};
use crate::sea_colour::Scattering;
use crate::Error;

mod frames;
mod render;
mod run;
pub use run::run;

#[derive(Parser, Debug)]
#[command(
    name = "waterlight",
    version,
    about = "Headless GPU rendering of the optical effects of water (Iwasaki's thesis)"
)]
pub struct Cli {
    /// More log lines on stderr: -v adds waterlight's INFO lines (the GL renderer, the passes'
    /// setup), -vv DEBUG. Without it only warnings and errors are logged; RUST_LOG overrides.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(clap::Args, Debug, Clone)]
pub struct SceneArgs {
    /// A preset name (see `waterlight list`) or a scene file (TOML).
    pub scene: String,
    /// Override the image size, e.g. 320x240 (each side 1..=16384 pixels).
    #[arg(long, value_parser = parse_size, allow_hyphen_values = true)]
    pub size: Option<(usize, usize)>,
    /// Set a scene key, as in the file and checked as the file's are (repeatable):
    /// -D sun.zenith_deg=50 -D surface.time=2. Dotted keys name tables; array elements by
    /// index (objects.0.position). The value is TOML (50, 2.5, true, "text", [1, 2, 3]); a
    /// bare word that is not TOML is a string (-D water.type=custom).
    #[arg(
        short = 'D',
        long = "define",
        value_name = "KEY=VALUE",
        value_parser = parse_define,
        allow_hyphen_values = true
    )]
    pub defines: Vec<Override>,
    /// The GPU method: `thesis` (each step as published) or `corrected` (every departure
    /// that brings it to the reference); as -D method=…, over the scene file's `method`.
    /// `validate` takes both (`--method thesis,corrected`), against one reference.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub method: Vec<crate::scene::Method>,
    /// Print the scene as this command would use it (-D and --size applied, every default
    /// filled in) as TOML on stdout, and exit: nothing is rendered or written. It loads back to
    /// the same scene; OBJ and height-map paths are printed absolute, so the file can be saved
    /// anywhere.
    #[arg(long)]
    pub print_scene: bool,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List the presets.
    List {
        /// The presets as a JSON array of {name, description, pipeline, size}: on stdout with
        /// `--json` alone or `--json -` (stdout then holds nothing else), or to FILE (.json).
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
        json: Option<JsonOut>,
    },
    /// Show the GL backend, renderer, version and limits.
    Info {
        /// The headless backend: auto (EGL, then OSMesa), egl or osmesa.
        #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
        backend: BackendChoice,
        /// The OpenGL profile: core33 (desktop GL 3.3+ core) or es30 (OpenGL ES 3.0, EGL only).
        #[arg(long, value_enum, default_value_t = Profile::Core33)]
        profile: Profile,
        /// All of it as one JSON object: on stdout with `--json` alone or `--json -` (stdout then
        /// holds nothing else), or to FILE (.json).
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
        json: Option<JsonOut>,
    },
    /// Render a scene with the GPU method.
    Render(RenderArgs),
    /// Render a scene with the CPU reference (slow, brute force).
    Reference {
        #[command(flatten)]
        scene: SceneArgs,
        /// The reference image, scene-referred EXR (linear sRGB primaries). Optional with
        /// --multiple: without it the deterministic reference is not computed at all.
        #[arg(long, required_unless_present_any = ["print_scene", "multiple"])]
        exr: Option<PathBuf>,
        /// Also the reference as an image in the format its extension names (.png
        /// display-referred, .exr scene-referred).
        #[arg(short, long, requires = "exr")]
        output: Option<PathBuf>,
        /// §3: scattering orders in the water, as for `render` (not all: that is --multiple).
        #[arg(long, value_enum, default_value_t = Scattering::Double)]
        scattering: Scattering,
        /// §3: also run the Monte Carlo multiple-scattering reference with N paths a pixel and
        /// write it to this EXR: RGB all orders plus the surface reflection, and each part as
        /// its own layer (`reflected.R`…, `single.*` order 1, `second.*` order 2, `higher.*`
        /// orders 3 and beyond; the four layers sum to RGB).
        #[arg(long, value_name = "EXR", requires = "paths")]
        multiple: Option<PathBuf>,
        /// Monte Carlo paths a pixel for --multiple (at least 1).
        #[arg(long, value_name = "N")]
        paths: Option<usize>,
        /// Seed of --multiple's random streams: the same seed gives the same bytes, whatever
        /// the number of threads.
        #[arg(long, value_name = "N", default_value_t = 1, requires = "multiple")]
        seed: u64,
    },
    /// Benchmark presets: GPU median time and per-pass breakdown, reference time, thesis time.
    Bench {
        /// Presets (default: every thesis figure preset).
        presets: Vec<String>,
        /// Timed runs a preset (the median is reported).
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Size of the reference render (its time is scaled to the full size by pixel count).
        #[arg(long, value_parser = parse_size, default_value = "80x60")]
        reference_size: (usize, usize),
        /// Time the GPU method only: no reference render, no error breakdown.
        #[arg(long)]
        gpu_only: bool,
        /// The headless backend: auto (EGL, then OSMesa), egl or osmesa.
        #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
        backend: BackendChoice,
        /// The OpenGL profile: core33 (desktop GL 3.3+ core) or es30 (OpenGL ES 3.0, EGL only).
        #[arg(long, value_enum, default_value_t = Profile::Core33)]
        profile: Profile,
        /// The rows as a JSON array, the error figures as numbers: on stdout with `--json`
        /// alone or `--json -` (the table then goes to stderr), or to FILE (.json) beside the
        /// table on stdout.
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
        json: Option<JsonOut>,
        /// Set a scene key in every preset benchmarked, as `render -D` (repeatable).
        #[arg(
            short = 'D',
            long = "define",
            value_name = "KEY=VALUE",
            value_parser = parse_define,
            allow_hyphen_values = true
        )]
        defines: Vec<Override>,
        /// The methods benchmarked, a row each per preset: thesis, corrected, or both
        /// (`--method thesis,corrected`); without it, each preset's own.
        #[arg(long, value_enum, value_delimiter = ',')]
        method: Vec<crate::scene::Method>,
        /// Measure this machine's limits alone (blended RGBA32F fill, small triangles, a draw
        /// call, RGBA32F read-back; a few seconds), no preset. Every bench row carries them too,
        /// with each pass's share of them.
        #[arg(long, conflicts_with_all = ["presets", "method", "defines"])]
        limits: bool,
    },
    /// Render GPU and reference, print their difference, write GPU | reference | difference.
    Validate {
        #[command(flatten)]
        scene: SceneArgs,
        /// §3: scattering orders in the water, for both (not all: the reference it compares
        /// with has orders 1 and 2; compare all orders with `reference --multiple` and `diff`).
        #[arg(long, value_enum, default_value_t = Scattering::Double)]
        scattering: Scattering,
        /// Side-by-side PNG: GPU, reference, relative-error heat map (0–10%).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// The headless backend: auto (EGL, then OSMesa), egl or osmesa.
        #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
        backend: BackendChoice,
        /// Exit 1 when the GPU image's relative RMSE against the reference exceeds this.
        #[arg(long, value_name = "X", value_parser = parse_threshold)]
        threshold: Option<f64>,
        /// The OpenGL profile: core33 (desktop GL 3.3+ core) or es30 (OpenGL ES 3.0, EGL only).
        #[arg(long, value_enum, default_value_t = Profile::Core33)]
        profile: Profile,
        /// The difference's figures, scene, size, backend and times as one JSON object: on
        /// stdout with `--json` alone or `--json -` (the summary line then goes to stderr), or
        /// to FILE (.json).
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
        json: Option<JsonOut>,
    },
    /// §3: GPU vs reference as sample planes, directions and the map grid are refined.
    Converge {
        #[command(flatten)]
        scene: SceneArgs,
        /// The headless backend: auto (EGL, then OSMesa), egl or osmesa.
        #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
        backend: BackendChoice,
        /// The OpenGL profile: core33 (desktop GL 3.3+ core) or es30 (OpenGL ES 3.0, EGL only).
        #[arg(long, value_enum, default_value_t = Profile::Core33)]
        profile: Profile,
        /// The convergence rows as a JSON array: on stdout with `--json` alone or `--json -`
        /// (the table then goes to stderr), or to FILE (.json) beside the table on stdout.
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
        json: Option<JsonOut>,
    },
    /// Compare two EXR images: relative RMSE, max error, PSNR (b is the reference).
    Diff {
        /// The image compared (EXR, linear; or PNG, display-referred, decoded to linear).
        a: PathBuf,
        /// The reference (EXR or PNG, as A).
        b: PathBuf,
        /// Relative-error heat map PNG (0–10% full scale).
        #[arg(long)]
        heatmap: Option<PathBuf>,
        /// Exit 1 when A's relative RMSE against B exceeds this.
        #[arg(long, value_name = "X", value_parser = parse_threshold)]
        threshold: Option<f64>,
        /// The figures as one JSON object (numbers; non-finite ones null): on stdout with
        /// `--json` alone or `--json -` (stdout then holds nothing else), or to FILE (.json).
        #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
        json: Option<JsonOut>,
    },
}

/// `waterlight render`'s arguments.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The image, in the format its extension names: .png display-referred (sRGB, after the
    /// scene's exposure and tone map), .exr scene-referred (as --exr). -o or --exr is needed,
    /// but for --print-scene.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Scene-referred EXR: linear sRGB primaries, spectral radiance weighted by the CIE
    /// matching functions (W m⁻² sr⁻¹; Y = ∫ L ȳ dλ).
    #[arg(long)]
    pub exr: Option<PathBuf>,
    /// JSON statistics: scene, size, backend, renderer, per-pass milliseconds, total.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// The statistics of --stats as JSON on stdout with `--json` alone or `--json -` (stdout
    /// then holds nothing else), or to FILE (.json); with --frames an array, a row per frame.
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-", value_parser = parse_json_out)]
    pub json: Option<JsonOut>,
    /// The headless backend: auto (EGL, then OSMesa), egl or osmesa.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// The OpenGL profile: core33 (desktop GL 3.3+ core) or es30 (OpenGL ES 3.0, EGL only).
    #[arg(long, value_enum, default_value_t = Profile::Core33)]
    pub profile: Profile,
    /// Write a plain-text log of every pass: thesis step, target, full render state, draws.
    #[arg(long)]
    pub trace_passes: Option<PathBuf>,
    /// §3: scattering in the water — none, single, second (order alone), double (both), all
    /// (every order: the corrected method's default; refused in the thesis method, whose
    /// default is double).
    #[arg(long, value_enum)]
    pub scattering: Option<Scattering>,
    /// §3: write the luminance, VSF, attenuation and scattering maps as EXR into DIR.
    #[arg(long, value_name = "DIR")]
    pub dump_maps: Option<PathBuf>,
    /// §4: write the irradiance on every sample plane (plane_NN.exr, planes.json) and on
    /// the objects as seen (objects.exr, with world positions) as EXR into DIR.
    #[arg(long, value_name = "DIR")]
    pub dump_caustics: Option<PathBuf>,
    /// §4, with --dump-caustics: also the area-averaged maps (area_plane_NN.exr, area_floor.exr
    /// on a flat floor's own plane when no sample plane lies on it, area.json): each texel the
    /// flux through it over its area, as a photon tracer's film records it.
    #[arg(long, requires = "dump_caustics")]
    pub dump_area: bool,
    /// The area-averaged maps' texel, metres (default: a quarter of a surface cell).
    #[arg(long, value_name = "METRES", requires = "dump_area", value_parser = parse_texel, allow_hyphen_values = true)]
    pub dump_texel: Option<f32>,
    /// §5 animations: render frames A..B (or A..=B) of the scene's `[animation]` table; -o then
    /// needs a frame-number placeholder, e.g. out/frame_{:04}.png (--exr likewise).
    #[arg(long, value_name = "A..B", value_parser = frames::parse_frames)]
    pub frames: Option<std::ops::Range<usize>>,
    /// With --frames: render only frames k with k mod n = i (0 <= i < n); every shard gives
    /// the same files a single run would.
    #[arg(long, value_name = "i/n", value_parser = frames::parse_shard, requires = "frames")]
    pub shard: Option<(usize, usize)>,
}

/// Where `--json` sends its document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum JsonOut {
    /// stdout (`--json` alone, or `--json -`): one JSON document and nothing else there.
    Stdout,
    /// A file, written whole ([`output::write_json`]).
    File(PathBuf),
}

fn parse_json_out(s: &str) -> Result<JsonOut, String> {
    Ok(match s {
        "-" => JsonOut::Stdout,
        _ => JsonOut::File(PathBuf::from(s)),
    })
}

impl JsonOut {
    /// The file it writes, if it writes one (for the checks of the outputs' names and folders).
    pub fn file(&self) -> Option<&PathBuf> {
        match self {
            JsonOut::Stdout => None,
            JsonOut::File(p) => Some(p),
        }
    }

    /// Whether the document goes to stdout (human-readable text then goes to stderr).
    pub fn is_stdout(&self) -> bool {
        *self == JsonOut::Stdout
    }

    /// Writes `value` where it goes: on stdout, or to the file atomically.
    pub fn write<T: Serialize + ?Sized>(&self, value: &T) -> Result<(), Error> {
        match self {
            JsonOut::Stdout => output::print_json(value)?,
            JsonOut::File(p) => output::write_json(p, value)?,
        }
        Ok(())
    }
}

/// The file of an optional `--json`.
fn json_file(json: Option<&JsonOut>) -> Option<&PathBuf> {
    json.and_then(JsonOut::file)
}

/// Whether an optional `--json` goes to stdout.
fn json_on_stdout(json: Option<&JsonOut>) -> bool {
    json.is_some_and(JsonOut::is_stdout)
}

/// Prints a command's human-readable text: on stdout, or on stderr when `--json` has stdout;
/// above the progress bar, if one is shown.
fn human(json: Option<&JsonOut>, text: &str) {
    crate::kit::progress::suspend(|| {
        if json_on_stdout(json) {
            eprintln!("{text}");
        } else {
            println!("{text}");
        }
    })
}

fn parse_texel(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}`: a texel is a number of metres > 0")),
    }
}

fn parse_threshold(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x >= 0.0)
        .ok_or_else(|| format!("`{s}`: expected a relative RMSE, a number >= 0 (e.g. 0.01)"))
}

/// Fails with [`Error::Threshold`] when `relative_rmse` exceeds `threshold` (if one was given).
fn check_threshold(what: &str, relative_rmse: f64, threshold: Option<f64>) -> Result<(), Error> {
    match threshold {
        Some(t) if relative_rmse.is_nan() || relative_rmse > t => Err(Error::Threshold {
            what: what.to_string(),
            relative_rmse,
            threshold: t,
        }),
        _ => Ok(()),
    }
}

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}`: expected WIDTHxHEIGHT, e.g. 640x480"))?;
    // The scene's own range for `image.width` and `image.height`, checked here so that a bad
    // size is a usage error naming the key.
    let p = |v: &str, key: &str| {
        v.trim()
            .parse::<usize>()
            .ok()
            .filter(|n| (1..=16384).contains(n))
            .ok_or_else(|| {
                format!(
                    "`{s}`: key `{key}`: expected an integer in 1..=16384, found `{}`",
                    v.trim()
                )
            })
    };
    Ok((p(w, "image.width")?, p(h, "image.height")?))
}

fn parse_define(s: &str) -> Result<Override, String> {
    Override::parse(s)
}

impl SceneArgs {
    /// The scene, with `--size` and the `-D` overrides set in its TOML before validation (an
    /// error in an overridden value is a usage error: exit 2).
    pub fn load(&self) -> Result<Scene, Error> {
        Ok(self.load_one()?.scene)
    }

    fn load_one(&self) -> Result<crate::scene::Loaded, Error> {
        if self.method.len() > 1 {
            return Err(Error::Usage(
                "--method takes one method here (validate and bench take several)".into(),
            ));
        }
        self.load_with(self.method.first().copied())
    }

    /// The scene once for each `--method` given, in their order (the file's own without one).
    pub fn load_each(&self) -> Result<Vec<Scene>, Error> {
        let methods: Vec<Option<crate::scene::Method>> = match &self.method[..] {
            [] => vec![None],
            m => m.iter().copied().map(Some).collect(),
        };
        methods.into_iter().map(|m| Ok(self.load_with(m)?.scene)).collect()
    }

    /// `--print-scene`: the scene as [`SceneArgs::load`] reads it, as TOML on stdout.
    pub fn print(&self) -> Result<(), Error> {
        let loaded = self.load_one()?;
        let text = loaded.to_toml()?;
        print!(
            "# The scene `{}` as waterlight reads it: every default filled in, paths absolute.\n{text}",
            loaded.scene.name
        );
        Ok(())
    }

    fn load_with(&self, method: Option<crate::scene::Method>) -> Result<crate::scene::Loaded, Error> {
        let mut overrides = Vec::new();
        if let Some((w, h)) = self.size {
            let shown = format!("--size {w}x{h}");
            for (key, v) in [("image.width", w), ("image.height", h)] {
                overrides.push(Override::new(&shown, key, v as i64).map_err(Error::Usage)?);
            }
        }
        if let Some(m) = method {
            overrides.push(Override::new(format!("--method {m}"), "method", m.name()).map_err(Error::Usage)?);
        }
        overrides.extend(self.defines.iter().cloned());
        Scene::load_with(&self.scene, &overrides).map_err(|e| match e {
            SceneError::Override(_) => Error::Usage(e.to_string()),
            e => e.into(),
        })
    }
}

impl Command {
    /// The scene arguments of a command that loads one scene.
    fn scene_args(&self) -> Option<&SceneArgs> {
        match self {
            Command::Render(r) => Some(&r.scene),
            Command::Reference { scene, .. } | Command::Validate { scene, .. } | Command::Converge { scene, .. } => {
                Some(scene)
            }
            _ => None,
        }
    }
}

/// The statistics written by `render --stats` and `--json` (with `--frames`, one a frame).
#[derive(Serialize)]
pub struct Stats<'a> {
    /// The frame's number (`--frames` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame: Option<usize>,
    pub scene: &'a str,
    pub method: crate::scene::Method,
    pub width: usize,
    pub height: usize,
    pub bands: &'a [f32],
    pub backend: crate::gl::BackendKind,
    pub profile: Profile,
    pub display: &'a str,
    pub renderer: &'a str,
    pub gl_version: &'a str,
    pub passes: &'a [PassTime],
    /// Mean linear sRGB radiance of the image.
    pub mean_rgb: [f32; 3],
    pub setup_ms: f64,
    pub render_ms: f64,
    pub total_ms: f64,
}

impl<'a> Stats<'a> {
    /// The statistics of one image of `scene` rendered on the context `info` describes: its
    /// passes' times, its mean radiance and (setup, render, total) milliseconds.
    fn new(
        scene: &'a Scene,
        info: &'a crate::gl::GlInfo,
        frame: Option<usize>,
        (passes, mean_rgb): (&'a [PassTime], [f32; 3]),
        (setup_ms, render_ms, total_ms): (f64, f64, f64),
    ) -> Stats<'a> {
        Stats {
            frame,
            scene: &scene.name,
            method: scene.method,
            width: scene.image.width,
            height: scene.image.height,
            bands: &scene.bands.centres,
            backend: info.backend,
            profile: info.profile,
            display: &info.display,
            renderer: &info.renderer,
            gl_version: &info.version,
            passes,
            mean_rgb,
            setup_ms,
            render_ms,
            total_ms,
        }
    }
}

/// The format of an image output, from its name's extension (case-insensitive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ImageFormat {
    /// Display-referred 8-bit sRGB.
    Png,
    /// Scene-referred 32-bit float, linear.
    Exr,
}

impl ImageFormat {
    /// The format `p` names; `flag` (the option that gave it) names it in the error.
    fn of(p: &std::path::Path, flag: &str) -> Result<ImageFormat, Error> {
        match p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(ImageFormat::Png),
            Some("exr") => Ok(ImageFormat::Exr),
            _ => Err(Error::Usage(format!(
                "{flag} {}: the format comes from the extension; give a name ending in .png (display-referred) or .exr (scene-referred)",
                p.display()
            ))),
        }
    }

    /// Writes `image` to `p` in this format, into `batch`.
    fn stage(
        self,
        batch: &mut crate::output::Batch,
        p: &std::path::Path,
        image: &crate::output::Image,
        display: &crate::output::Display,
    ) -> Result<(), Error> {
        match self {
            ImageFormat::Png => batch.png(p, image, display)?,
            ImageFormat::Exr => batch.exr(p, image)?,
        }
        Ok(())
    }
}

/// Refuses outputs whose name does not end in the format written there (case-insensitive),
/// before any work is done: a PNG is not written under `x.exr`, nor an EXR under `x.png`, nor
/// JSON statistics over an image. Each output: (path, extension, the flag that gave it).
fn check_formats(outputs: &[(Option<&PathBuf>, &str, &str)]) -> Result<(), Error> {
    for (p, ext, flag) in outputs {
        let Some(p) = p else { continue };
        let found = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !found.eq_ignore_ascii_case(ext) {
            let other = match (*ext, *flag) {
                ("png", _) => " (an EXR goes to --exr)",
                ("exr", _) => " (a PNG goes to -o/--output)",
                ("json", "--json") => " (--json alone, or --json -, prints it on stdout)",
                _ => "",
            };
            return Err(Error::Usage(format!(
                "{flag} {}: writes {}; give a name ending in .{ext}{other}",
                p.display(),
                ext.to_uppercase()
            )));
        }
    }
    Ok(())
}

/// `p` made absolute with `.` and `..` folded away (without following links).
fn lexical(p: &std::path::Path) -> PathBuf {
    use std::path::Component;
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            c => out.push(c),
        }
    }
    out
}

/// Refuses outputs whose directory does not exist, an output that is a directory, or one path
/// given for two outputs, before any work is done.
fn check_outputs(paths: &[Option<&PathBuf>]) -> Result<(), Error> {
    let given: Vec<&PathBuf> = paths.iter().flatten().copied().collect();
    for (i, a) in given.iter().enumerate() {
        let same = |b: &PathBuf| lexical(a) == lexical(b);
        if given[i + 1..].iter().any(|b| same(b)) {
            return Err(Error::Usage(format!(
                "{} is given for two outputs: each output needs a path of its own",
                a.display()
            )));
        }
    }
    for p in paths.iter().flatten() {
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        if !dir.is_dir() {
            return Err(Error::Usage(format!(
                "{}: directory {} does not exist",
                p.display(),
                dir.display()
            )));
        }
        if p.is_dir() {
            return Err(Error::Usage(format!(
                "{}: is a directory; an output needs a file name",
                p.display()
            )));
        }
    }
    Ok(())
}
