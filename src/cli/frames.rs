//! `render --frames A..B [--shard i/n]`: an animation as a numbered sequence of PNGs.
//!
//! Frame k is the scene at t = k / fps (`surface_caustics::animate`), computed from t = 0 by
//! the same steps whichever frames a process renders, so shard i of n (frames k with
//! k mod n = i, 0 ≤ i < n) gives exactly the files one process rendering all of them would:
//! any batch system (GNU parallel, a Slurm array, Kubernetes indexed jobs) can split an
//! animation by passing its task index as i.
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::gl::Context;
use crate::output;
use crate::pipeline::{Pipeline, RenderOptions};
use crate::scene::{PipelineKind, Scene};
use crate::Error;

/// `A..B` (B exclusive) or `A..=B`.
pub fn parse_frames(s: &str) -> Result<Range<usize>, String> {
    let bad = || format!("expected frames as A..B or A..=B (e.g. 0..120), found `{s}`");
    let (a, b, inclusive) = if let Some((a, b)) = s.split_once("..=") {
        (a, b, true)
    } else if let Some((a, b)) = s.split_once("..") {
        (a, b, false)
    } else {
        return Err(bad());
    };
    let a: usize = a.trim().parse().map_err(|_| bad())?;
    let b: usize = b.trim().parse().map_err(|_| bad())?;
    let b = if inclusive { b + 1 } else { b };
    if b <= a || b - a > 1_000_000 {
        return Err(format!("frames `{s}`: an empty or absurd range"));
    }
    Ok(a..b)
}

/// `i/n` with 0 ≤ i < n.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("expected a shard as i/n with 0 <= i < n (e.g. 0/4), found `{s}`");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The frames of `range` that shard (i, n) renders.
pub fn shard_frames(range: Range<usize>, shard: (usize, usize)) -> Vec<usize> {
    range.filter(|k| k % shard.1 == shard.0).collect()
}

/// The output path of frame k: the pattern's `{}` or `{:0N}` (N digits, zero-padded) replaced
/// by k. A pattern without a placeholder is refused (every frame would overwrite the last).
pub fn frame_path(pattern: &Path, k: usize) -> Result<PathBuf, Error> {
    let s = pattern.to_string_lossy();
    let usage = || {
        Error::Usage(format!(
            "-o {s}: with --frames the output needs a frame-number placeholder, e.g. out/frame_{{:04}}.png"
        ))
    };
    let start = s.find('{').ok_or_else(usage)?;
    let end = start + s[start..].find('}').ok_or_else(usage)?;
    let spec = &s[start + 1..end];
    let num = match spec {
        "" => k.to_string(),
        _ => {
            let width = spec
                .strip_prefix(":0")
                .and_then(|w| w.parse::<usize>().ok())
                .filter(|&w| w <= 12)
                .ok_or_else(usage)?;
            format!("{k:0width$}")
        }
    };
    Ok(PathBuf::from(format!("{}{}{}", &s[..start], num, &s[end + 1..])))
}

/// One frame's figures for `--stats`/`--json` (a [`super::Stats`] row each).
struct FrameFigures {
    frame: usize,
    passes: Vec<crate::kit::PassTime>,
    mean_rgb: [f32; 3],
    setup_ms: f64,
    render_ms: f64,
    total_ms: f64,
}

/// `render --frames`: the shard's frames of an animated scene (`[animation]`), each written
/// whole, by one pipeline given each frame's scene in turn (its programs compiled once). With
/// `--stats` or `--json`, the statistics as an array with a row per frame, written after the
/// last frame.
pub(super) fn render_frames(
    scene: &Scene,
    (backend, profile): (crate::gl::BackendChoice, crate::gl::Profile),
    (range, shard): (std::ops::Range<usize>, (usize, usize)),
    (output, exr): (Option<(&Path, super::ImageFormat)>, Option<&Path>),
    (stats, json): (Option<&Path>, Option<&super::JsonOut>),
) -> Result<(), Error> {
    // Each frame's images: the pattern and its format.
    let patterns: Vec<(&Path, super::ImageFormat)> = output
        .into_iter()
        .chain(exr.map(|e| (e, super::ImageFormat::Exr)))
        .collect();
    if scene.animation.is_none() {
        return Err(Error::Usage(format!(
            "--frames: scene `{}` is not an animation (it has no [animation] table)",
            scene.name
        )));
    }
    if let Some(a) = &scene.animation {
        if range.end > a.frames {
            log::warn!(
                "--frames {}..{}: `{}`'s animation has {} frames ([animation] frames); frames past {} continue its motion",
                range.start,
                range.end,
                scene.name,
                a.frames,
                a.frames - 1
            );
        }
    }
    // Check the patterns and their folders before any work. The folder may hold the frame
    // number too, so every frame's folder is checked, each distinct one once.
    let list = shard_frames(range, shard);
    let mut seen = std::collections::HashSet::new();
    for &k in &list {
        let paths = patterns
            .iter()
            .map(|(p, _)| frame_path(p, k))
            .collect::<Result<Vec<_>, _>>()?;
        let folders: Vec<Option<PathBuf>> = paths.iter().map(|p| p.parent().map(Path::to_path_buf)).collect();
        if seen.insert(folders) {
            super::check_outputs(&paths.iter().map(Some).collect::<Vec<_>>())?;
        }
    }
    Pipeline::check(scene)?;
    let mut anim = crate::surface_caustics::animate::Animation::new(scene)?;
    let t_setup = Instant::now();
    let ctx = Context::new_with(backend, profile)?;
    // The statistics' per-pass times need each pass timed to its end, as for a still.
    let figures_wanted = stats.is_some() || json.is_some();
    ctx.set_profiling(figures_wanted);
    let first = anim.scene_at(*list.first().unwrap_or(&0))?;
    // Built once from the first frame's scene and given each frame's scene after it, keeping
    // its compiled programs. §5's pipeline is built from the already animated scene, not
    // through `Pipeline::new`/`Pipeline::set_scene`, which would animate it again to
    // `surface.time`.
    let mut pipeline = match scene.pipeline {
        PipelineKind::SurfaceCaustics => {
            Pipeline::SurfaceCaustics(Box::new(crate::surface_caustics::SurfaceCaustics::new(&ctx, &first)?))
        }
        _ => Pipeline::new(&ctx, &first)?,
    };
    let bar = crate::kit::progress::Phase::start(
        list.len(),
        &format!("{} shard {}/{}", scene.name, shard.0, shard.1),
        "frames",
    );
    let display = scene.image.display();
    let t0 = Instant::now();
    let mut figures = Vec::new();
    for &k in &list {
        // The first frame's setup is the context's and the pipeline's; the others' their scene's.
        let t_frame = if k == list[0] { t_setup } else { Instant::now() };
        if k != list[0] {
            let s = anim.scene_at(k)?;
            match &mut pipeline {
                Pipeline::SurfaceCaustics(sc) => crate::kit::Section::set_scene(sc.as_mut(), &ctx, &s)?,
                p => p.set_scene(&ctx, &s)?,
            }
        }
        let setup_ms = t_frame.elapsed().as_secs_f64() * 1e3;
        let t_render = Instant::now();
        let r = pipeline.render(&ctx, &RenderOptions::for_method(scene.method))?;
        let render_ms = t_render.elapsed().as_secs_f64() * 1e3;
        // A frame's images appear together.
        let mut batch = output::Batch::new();
        for (p, format) in &patterns {
            format.stage(&mut batch, &frame_path(p, k)?, &r.image, &display)?;
        }
        batch.commit()?;
        if figures_wanted {
            figures.push(FrameFigures {
                frame: k,
                mean_rgb: r.image.mean(),
                passes: r.timings,
                setup_ms,
                render_ms,
                total_ms: t_frame.elapsed().as_secs_f64() * 1e3,
            });
        }
        bar.inc(1);
    }
    drop(bar);
    if figures_wanted {
        let i = ctx.info();
        let rows: Vec<super::Stats> = figures
            .iter()
            .map(|f| {
                super::Stats::new(
                    scene,
                    i,
                    Some(f.frame),
                    (&f.passes, f.mean_rgb),
                    (f.setup_ms, f.render_ms, f.total_ms),
                )
            })
            .collect();
        if let Some(p) = stats {
            output::write_json(p, &rows)?;
        }
        if let Some(j) = json {
            j.write(&rows)?;
        }
    }
    eprintln!(
        "rendered {} frames of `{}` (shard {}/{}) on {} in {:.1} s → {}",
        list.len(),
        scene.name,
        shard.0,
        shard.1,
        ctx.info().renderer,
        t0.elapsed().as_secs_f64(),
        patterns[0].0.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_shards_and_paths() {
        assert_eq!(parse_frames("0..120"), Ok(0..120));
        assert_eq!(parse_frames("3..=5"), Ok(3..6));
        assert!(parse_frames("5..5").is_err() && parse_frames("x..3").is_err() && parse_frames("7").is_err());
        assert_eq!(parse_shard("1/4"), Ok((1, 4)));
        assert!(parse_shard("4/4").is_err() && parse_shard("1/0").is_err() && parse_shard("a/b").is_err());
        assert_eq!(shard_frames(0..10, (1, 4)), vec![1, 5, 9]);
        let all: Vec<usize> = (0..3).flat_map(|i| shard_frames(0..10, (i, 3))).collect();
        let mut sorted = all.clone();
        sorted.sort();
        assert_eq!(sorted, (0..10).collect::<Vec<_>>(), "the shards partition the frames");
        assert_eq!(
            frame_path(Path::new("out/frame_{:04}.png"), 7).unwrap(),
            PathBuf::from("out/frame_0007.png")
        );
        assert_eq!(frame_path(Path::new("f{}.png"), 12).unwrap(), PathBuf::from("f12.png"));
        assert!(frame_path(Path::new("f.png"), 1).is_err());
        assert!(frame_path(Path::new("f{:x}.png"), 1).is_err());
    }
}
