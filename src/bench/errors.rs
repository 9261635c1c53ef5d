//! What `bench` prints of the error: the whole-image error split by part (§4) and the
//! matched comparison at several frames (§5), each figure's numbers named ([`ErrorFigure`]).
use serde::Serialize;

use crate::gl::Context;
use crate::scene::{PipelineKind, Scene};

/// One figure of [`error_breakdown`]: its numbers, named (errors as fractions: 0.01 is 1%),
/// as `bench --json` gives them; `Display` gives the line `bench` prints. In JSON an object
/// whose `figure` names the variant (`part`, `caustics_box_filtered`, …).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "figure", rename_all = "snake_case")]
pub enum ErrorFigure {
    /// §4: the GPU against the reference for one part of the image alone, point-sampled.
    Part {
        /// `ambient + Snell's window`, `shafts` or `caustics (point-sampled)`.
        part: &'static str,
        /// ‖GPU − reference‖ of the part over ‖reference‖ of the whole image (the parts'
        /// squares add up to the whole image's).
        share_of_image: f64,
        /// ‖GPU − reference‖ of the part over ‖reference‖ of the part.
        of_part: f64,
    },
    /// §4: the caustics with the GPU's `supersample` × `supersample` samples a pixel
    /// box-filtered, as [`ErrorFigure::Part`].
    CausticsBoxFiltered {
        /// Samples a pixel along each axis.
        supersample: usize,
        /// As [`ErrorFigure::Part`]'s.
        share_of_image: f64,
        /// As [`ErrorFigure::Part`]'s.
        of_part: f64,
    },
    /// §4: the whole image with the footprints matched (the caustics box-filtered, the rest
    /// point-sampled as the reference's).
    FootprintsMatched {
        /// ‖GPU − reference‖ over ‖reference‖, the whole image.
        relative_error: f64,
    },
    /// §5: the caustic irradiance on the submerged objects at `time_s`, `supersample`² box
    /// filtered both.
    Caustic {
        /// The scene's time, seconds.
        time_s: f32,
        /// sqrt(Σ (GPU − reference)² / Σ reference²) over `pixels`; NaN (JSON `null`) when
        /// `pixels` is 0: no pixel sees the objects through the water alone.
        nrmse: f32,
        /// Σ GPU / Σ reference − 1; NaN (`null`) as `nrmse`.
        bias: f32,
        /// Output pixels counted.
        pixels: usize,
        /// Sub-pixels a pixel along each axis.
        supersample: usize,
    },
    /// §5: the radiance at `time_s`, `supersample`² box-filtered, every pixel and without the
    /// sun glints.
    Radiance {
        /// The scene's time, seconds.
        time_s: f32,
        /// nRMSE over every output pixel.
        whole_nrmse: f32,
        /// Output pixels masked as glints.
        glint_pixels: usize,
        /// nRMSE without the glint pixels.
        nrmse_without_glints: f32,
        /// Sub-pixels a pixel along each axis.
        supersample: usize,
    },
    /// §5: the radiance without the glints at `time_s`, by what every sub-pixel of an output
    /// pixel sees.
    RadianceByKind {
        /// The scene's time, seconds.
        time_s: f32,
        /// A row per kind present.
        kinds: Vec<KindError>,
    },
}

/// The radiance error of one kind of pixel, in [`ErrorFigure::RadianceByKind`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KindError {
    /// What the pixels see (`Floor`, `ObjectBelow`, …).
    pub kind: String,
    /// nRMSE over them.
    pub nrmse: f32,
    /// Output pixels.
    pub pixels: usize,
}

impl ErrorFigure {
    /// The scene time the figure is at (§5's), seconds.
    pub fn time_s(&self) -> Option<f32> {
        match self {
            ErrorFigure::Caustic { time_s, .. }
            | ErrorFigure::Radiance { time_s, .. }
            | ErrorFigure::RadianceByKind { time_s, .. } => Some(*time_s),
            _ => None,
        }
    }
}

impl std::fmt::Display for ErrorFigure {
    /// The figure's line (without its time: the table prefixes it where a row has several).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ErrorFigure::Part {
                part,
                share_of_image,
                of_part,
            } => write!(
                f,
                "{part}: {:.2}% of the whole image ({:.1}% of the part)",
                100.0 * share_of_image,
                100.0 * of_part
            ),
            ErrorFigure::CausticsBoxFiltered {
                supersample: ss,
                share_of_image,
                of_part,
            } => write!(
                f,
                "caustics, GPU {ss}×{ss} samples a pixel, box-filtered: {:.2}% of the whole image ({:.1}% of the part)",
                100.0 * share_of_image,
                100.0 * of_part
            ),
            ErrorFigure::FootprintsMatched { relative_error } => write!(
                f,
                "whole image, footprints matched (caustics as above, the rest point-sampled as the reference's): {:.2}%",
                100.0 * relative_error
            ),
            ErrorFigure::Caustic { pixels: 0, .. } => write!(
                f,
                "caustic irradiance on the submerged objects: no pixel sees them through the water alone"
            ),
            ErrorFigure::Caustic {
                nrmse,
                bias,
                pixels,
                supersample: ss,
                ..
            } => write!(
                f,
                "caustic irradiance on the submerged objects: nRMSE {:.1}%, bias {:+.1}% ({pixels} px, {ss}×{ss} box-filtered both)",
                100.0 * nrmse,
                100.0 * bias
            ),
            ErrorFigure::Radiance {
                whole_nrmse,
                glint_pixels,
                nrmse_without_glints,
                supersample: ss,
                ..
            } => write!(
                f,
                "radiance: whole image {:.2}%, without the {glint_pixels} sun-glint pixels {:.1}% (nRMSE, {ss}×{ss} box-filtered)",
                100.0 * whole_nrmse,
                100.0 * nrmse_without_glints
            ),
            ErrorFigure::RadianceByKind { kinds, .. } => {
                let parts: Vec<String> = kinds
                    .iter()
                    .map(|k| format!("{} {:.1}% ({} px)", k.kind, 100.0 * k.nrmse, k.pixels))
                    .collect();
                write!(
                    f,
                    "radiance without the glints, by what every sub-pixel of an output pixel sees: {}",
                    parts.join(", ")
                )
            }
        }
    }
}

/// What the whole-image error is made of, for the pipelines where it mixes parts of very
/// different accuracy (`scene` at the reference's size, `reference` its whole reference image,
/// spectral; §5 at 160 pixels across):
///
/// - §4: GPU vs reference part by part (ambient + Snell's window, shafts, caustics), each as a
///   share of the whole reference image's norm (the shares' squares add up to the whole
///   image's) and relative to the part itself; and the caustics again with the GPU
///   supersampled 8× and box-filtered (the reference averages each pixel's footprint).
/// - §5: [`crate::reference::surface_caustics::matched_error`]: the caustic irradiance on the
///   submerged objects and the radiance without sun glints, both box-filtered from 8×8 finer
///   renders, for an animation at three of its frames ([`comparison_times`]).
pub fn error_breakdown(ctx: &Context, scene: &Scene, reference: &[f32]) -> Result<Vec<ErrorFigure>, crate::Error> {
    match scene.pipeline {
        PipelineKind::Underwater => underwater_breakdown(ctx, scene, reference),
        PipelineKind::SurfaceCaustics => surface_caustics_breakdown(ctx, scene),
        _ => Ok(Vec::new()),
    }
}

/// The frames of an animated §5 scene the matched comparison is made at: the still's time and
/// 1 s and 2 s after it, within the animation (fig12a: 1.5 s, ripples at their strongest half a
/// second after the drop; 2.5 s; 3.5 s, the teapot at rest and the ripples calmer). A still
/// scene: its own time.
pub fn comparison_times(scene: &Scene) -> Vec<f32> {
    let t0 = scene.surface.time;
    match &scene.animation {
        Some(a) => {
            let end = a.frames.saturating_sub(1) as f32 / a.fps.max(1e-3);
            [t0, t0 + 1.0, t0 + 2.0]
                .into_iter()
                .filter(|&t| t <= end + 1e-3)
                .collect()
        }
        None => vec![t0],
    }
}

/// §5's lines: [`crate::reference::surface_caustics::matched_error`] at 160 pixels across
/// (rendered 8×8 finer: enough pixels on the submerged objects), at each of
/// [`comparison_times`].
fn surface_caustics_breakdown(ctx: &Context, scene: &Scene) -> Result<Vec<ErrorFigure>, crate::Error> {
    use crate::reference::surface_caustics::{matched_error, MatchedSettings};
    let set = MatchedSettings::default();
    let ss = set.supersample;
    let times = comparison_times(scene);
    let mut figures = Vec::new();
    for &t in &times {
        let mut s = scene.clone();
        s.set_size(160, 160 * scene.image.height / scene.image.width.max(1))?;
        s.surface.time = t;
        crate::surface_caustics::animate::at_time(&mut s)?;
        let m = matched_error(&s, set, &mut |sc: &Scene| {
            Ok(crate::surface_caustics::SurfaceCaustics::new(ctx, sc)?
                .render(ctx)?
                .spectral)
        })?;
        let c = &m.caustic;
        figures.push(ErrorFigure::Caustic {
            time_s: t,
            nrmse: if c.pixels > 0 { c.nrmse } else { f32::NAN },
            bias: if c.pixels > 0 { c.bias } else { f32::NAN },
            pixels: c.pixels,
            supersample: ss,
        });
        figures.push(ErrorFigure::Radiance {
            time_s: t,
            whole_nrmse: m.image_nrmse,
            glint_pixels: m.glint_pixels,
            nrmse_without_glints: m.image_nrmse_no_glints,
            supersample: ss,
        });
        if !m.image_by_kind.is_empty() {
            figures.push(ErrorFigure::RadianceByKind {
                time_s: t,
                kinds: m
                    .image_by_kind
                    .iter()
                    .map(|(kind, e, n)| KindError {
                        kind: format!("{kind:?}"),
                        nrmse: *e,
                        pixels: *n,
                    })
                    .collect(),
            });
        }
    }
    Ok(figures)
}

fn underwater_breakdown(ctx: &Context, scene: &Scene, whole: &[f32]) -> Result<Vec<ErrorFigure>, crate::Error> {
    use crate::reference::underwater::{render_with, Settings};
    use crate::underwater::{Parts, Underwater};
    let norm = |v: &[f32]| v.iter().map(|x| (*x as f64).powi(2)).sum::<f64>().sqrt();
    let diff = |a: &[f32], b: &[f32]| norm(&a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<_>>());
    let set = Settings::default();
    let whole_norm = norm(whole).max(1e-30);
    let p = Underwater::new(ctx, scene)?;
    let only = |ambient, shafts, caustics| Parts {
        ambient,
        shafts,
        caustics,
    };
    let mut figures = Vec::new();
    let mut smooth = vec![0.0f32; whole.len()]; // the GPU's ambient + shafts, point-sampled
    for (name, parts) in [
        ("ambient + Snell's window", only(true, false, false)),
        ("shafts", only(false, true, false)),
        ("caustics (point-sampled)", only(false, false, true)),
    ] {
        let (g, _) = p.render_parts(ctx, parts)?;
        let (r, _) = render_with(scene, set, false, parts)?;
        let d = diff(&g.spectral, &r);
        figures.push(ErrorFigure::Part {
            part: name,
            share_of_image: d / whole_norm,
            of_part: d / norm(&r).max(1e-30),
        });
        if !parts.caustics {
            for (s, v) in smooth.iter_mut().zip(&g.spectral) {
                *s += v;
            }
        }
    }
    // The caustics with the GPU's pixel footprint matched to the reference's (which averages
    // the caustic radiance over each pixel exactly): SS × SS samples a pixel, box-filtered.
    // Caustic lines are far finer than these pixels: 8 × 8 samples still alias them.
    const SS: usize = crate::underwater::CAUSTIC_SUPERSAMPLING;
    let (w, h) = (scene.image.width, scene.image.height);
    let mut fine = scene.clone();
    fine.set_size(w * SS, h * SS)?;
    let (g, _) = Underwater::new(ctx, &fine)?.render_parts(ctx, only(false, false, true))?;
    let nb = scene.bands.len();
    let mut boxed = vec![0.0f32; w * h * nb];
    for (i, v) in g.spectral.iter().enumerate() {
        let (px, b) = (i / nb, i % nb);
        let (x, y) = (px % (w * SS) / SS, px / (w * SS) / SS);
        boxed[(y * w + x) * nb + b] += v / (SS * SS) as f32;
    }
    let (r, _) = render_with(scene, set, false, only(false, false, true))?;
    let d = diff(&boxed, &r);
    figures.push(ErrorFigure::CausticsBoxFiltered {
        supersample: SS,
        share_of_image: d / whole_norm,
        of_part: d / norm(&r).max(1e-30),
    });
    let matched: Vec<f32> = smooth.iter().zip(&boxed).map(|(a, b)| a + b).collect();
    figures.push(ErrorFigure::FootprintsMatched {
        relative_error: diff(&matched, whole) / whole_norm,
    });
    Ok(figures)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The figures print the lines `bench` printed from the same numbers, and serialise them as
    /// numbers (NaN as `null`).
    #[test]
    fn figures_print_their_line_and_serialise_their_numbers() {
        let c = ErrorFigure::Caustic {
            time_s: 1.5,
            nrmse: 0.123,
            bias: -0.01,
            pixels: 420,
            supersample: 8,
        };
        assert_eq!(
            c.to_string(),
            "caustic irradiance on the submerged objects: nRMSE 12.3%, bias -1.0% (420 px, 8×8 box-filtered both)"
        );
        assert_eq!(c.time_s(), Some(1.5));
        let v = serde_json::to_value(&c).unwrap();
        assert_eq!(v["figure"], "caustic");
        assert_eq!(v["pixels"], 420);
        assert!((v["nrmse"].as_f64().unwrap() - 0.123).abs() < 1e-6, "{v}");
        let none = ErrorFigure::Caustic {
            time_s: 0.5,
            nrmse: f32::NAN,
            bias: f32::NAN,
            pixels: 0,
            supersample: 8,
        };
        assert!(none.to_string().ends_with("no pixel sees them through the water alone"));
        assert!(serde_json::to_value(&none).unwrap()["nrmse"].is_null());
        let p = ErrorFigure::Part {
            part: "shafts",
            share_of_image: 0.0123,
            of_part: 0.456,
        };
        assert_eq!(p.to_string(), "shafts: 1.23% of the whole image (45.6% of the part)");
        assert_eq!(p.time_s(), None);
        let k = ErrorFigure::RadianceByKind {
            time_s: 2.5,
            kinds: vec![
                KindError {
                    kind: "Floor".into(),
                    nrmse: 0.05,
                    pixels: 12,
                },
                KindError {
                    kind: "ObjectBelow".into(),
                    nrmse: 0.2,
                    pixels: 3,
                },
            ],
        };
        assert_eq!(
            k.to_string(),
            "radiance without the glints, by what every sub-pixel of an output pixel sees: Floor 5.0% (12 px), ObjectBelow 20.0% (3 px)"
        );
        assert_eq!(serde_json::to_value(&k).unwrap()["kinds"][1]["pixels"], 3);
    }
}
