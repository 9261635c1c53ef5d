//! The harness of the mutation tests of issue 24 (`fuzz_scenes.rs`, `fuzz_corpus.rs`): cases
//! (a scene file, what to run, the outcome it must have), the judge, the worker process that
//! runs them, and paths into TOML values. The mutations are in `mutate.rs`.
//!
//! **How a test runs its cases.** In a child process (the test binary again, its `worker`
//! test, under `ulimit -v`), which reports each case on stdout as it goes. A panic is caught
//! in the child; an abort (an allocation failure), a signal or a case that runs over its time
//! limit kills only the child: the parent records that case as failed and starts a new child
//! after it. A failure prints the case, what was changed and the scene, which it also writes
//! under `target/tmp/fuzz_scenes/` so that `waterlight render <file> -o out.png` shows it.
//! Cases worth keeping whole go to `tests/fuzz/found/` (run by `fuzz_corpus.rs`).
//!
//! A case passes when it renders a finite image or returns an error that names a key (a
//! scene key such as `camera.position` in the message, or serde's line and column), never a
//! panic, an abort, a hang or a NaN pixel; cases can ask for more ([`Expect`]).
#![allow(dead_code)]
pub mod mutate;

use std::io::{BufRead, BufReader, Read};
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use toml::Value;
use waterlight::gl::Context;
use waterlight::pipeline::{Pipeline, RenderOptions};
use waterlight::scene::{presets, Scene, SceneError};

/// A case over `SLOW` is listed as slow.
pub const SLOW: Duration = Duration::from_secs(3);
/// Address space allowed to a worker (KiB, `ulimit -v`): memory without bounds aborts there,
/// not on the machine.
pub const WORKER_MEMORY_KIB: u64 = 4 << 20;
const JOB_ENV: &str = "WATERLIGHT_FUZZ_JOB";
/// The worker's lines on stdout start with this; the rest of the line is JSON.
const TAG: &str = "@@fuzz ";

// ---------------------------------------------------------------------------------------------
// Cases and what they must give

/// What a case runs after loading its scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Run {
    /// `Pipeline::new` + `render`, and for an animated scene the scene of frame 1.
    Gpu,
    /// `render` and the CPU reference (`waterlight::reference::render`).
    GpuAndReference,
    /// Frames 0..n as `render --frames` makes them (`Animation::scene_at`), each rendered.
    Frames(usize),
    /// For the harness's own test only: fails this way before loading the scene.
    Fault(Fault),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    Panic,
    Abort,
    Hang,
    /// An allocation beyond the worker's address space (Rust aborts on it).
    Alloc,
}

#[derive(Clone, Debug)]
pub enum Expect {
    /// A finite image or a clean error.
    Either,
    /// A finite image.
    Finite,
    /// A clean error: naming one of `keys` (any scene key when empty), with a memory estimate
    /// when `estimate`, and none of the texts in `forbid`; `why` says why it must be refused.
    Refused {
        keys: Vec<String>,
        estimate: bool,
        forbid: Vec<String>,
        why: Vec<String>,
    },
    /// A finite image, or a clean error naming one of `keys` (any key when empty) with a
    /// memory estimate when `estimate`.
    FiniteOrRefused { keys: Vec<String>, estimate: bool },
}

#[derive(Clone, Debug)]
pub struct Case {
    pub label: String,
    pub toml: String,
    pub run: Run,
    pub expect: Expect,
}

/// What one step of a case gave.
pub enum Got {
    Image {
        width: usize,
        height: usize,
        mean: [f32; 3],
        non_finite: usize,
    },
    /// An animation frame's scene (no render), with its time.
    Frame {
        t: f32,
    },
    Error {
        msg: String,
        kind: ErrKind,
    },
}

#[derive(Clone, Copy, PartialEq)]
pub enum ErrKind {
    /// A scene error or a pipeline's refusal naming a key.
    Clean,
    /// An error that names no key.
    Unclean,
    /// NaN or infinite pixels (`Error::NonFinite`).
    NonFinite,
}

/// Top-level keys and tables of a scene file: an error names a key when it contains one of
/// these followed by `.` or `[` and a field (`camera.position`, `objects[0].scale`).
pub const TABLES: [&str; 13] = [
    "image",
    "camera",
    "sun",
    "sky",
    "water",
    "surface",
    "bottom",
    "spectrum",
    "sea_colour",
    "underwater",
    "surface_caustics",
    "animation",
    "objects",
];

pub fn names_a_key(msg: &str) -> bool {
    if msg.contains("`pipeline`") || msg.contains("pipeline =") {
        return true;
    }
    TABLES.iter().any(|t| {
        msg.match_indices(t).any(|(i, _)| {
            let before = msg[..i].chars().next_back();
            let mut after = msg[i + t.len()..].chars();
            let word_start = before.is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
            let sep = after.next();
            let next = after.next();
            word_start
                && match sep {
                    Some('.') => next.is_some_and(|c| c.is_ascii_lowercase()),
                    Some('[') => next.is_some_and(|c| c.is_ascii_digit() || c == ']'),
                    _ => false,
                }
        })
    })
}

pub fn classify(e: &waterlight::Error) -> ErrKind {
    let msg = e.to_string();
    match e {
        waterlight::Error::NonFinite { .. } => ErrKind::NonFinite,
        waterlight::Error::Scene(s) => classify_scene(s),
        _ if names_a_key(&msg) => ErrKind::Clean,
        _ => ErrKind::Unclean,
    }
}

pub fn classify_scene(e: &SceneError) -> ErrKind {
    match e {
        // serde's own messages (unknown field, wrong type, missing field) are located by
        // line and column in the file, which shows the key.
        SceneError::Parse { message, .. } if message.contains("line ") && message.contains("column ") => ErrKind::Clean,
        SceneError::Parse { message, .. } if names_a_key(message) || message.contains('`') => ErrKind::Clean,
        SceneError::Invalid { key, .. }
            if names_a_key(&format!("{key} ")) || TABLES.contains(&key.as_str()) || key == "pipeline" =>
        {
            ErrKind::Clean
        }
        // A file that cannot be read (an OBJ model, a height map) is named by its path.
        SceneError::Io { .. } => ErrKind::Clean,
        SceneError::NotFound(..) => ErrKind::Clean,
        _ => ErrKind::Unclean,
    }
}

/// A memory estimate in a message: an amount with a unit.
pub fn has_estimate(msg: &str) -> bool {
    [" bytes", "KiB", "MiB", "GiB", "TiB", " kB", " MB", " GB", " TB"]
        .iter()
        .any(|u| msg.contains(u))
}

pub fn error_got(e: &waterlight::Error) -> Got {
    Got::Error {
        msg: e.to_string(),
        kind: classify(e),
    }
}

pub fn image_got(r: &waterlight::kit::Rendered) -> Got {
    Got::Image {
        width: r.image.width,
        height: r.image.height,
        mean: r.image.mean(),
        non_finite: r.image.non_finite_pixels() + r.spectral.iter().filter(|v| !v.is_finite()).count(),
    }
}

pub fn render_got(ctx: &Context, scene: &Scene) -> Got {
    match Pipeline::new(ctx, scene).and_then(|p| p.render(ctx, &RenderOptions::default())) {
        Ok(r) => image_got(&r),
        Err(e) => error_got(&e),
    }
}

/// Runs a case's steps: (what, what it gave).
pub fn attempt(ctx: &Context, case: &Case) -> Vec<(String, Got)> {
    if let Run::Fault(f) = case.run {
        match f {
            Fault::Panic => panic!("a deliberate panic"),
            Fault::Abort => std::process::abort(),
            Fault::Hang => loop {
                std::thread::sleep(Duration::from_secs(1));
            },
            Fault::Alloc => {
                let v = std::hint::black_box(vec![1u8; (WORKER_MEMORY_KIB as usize + (1 << 20)) << 10]);
                return vec![(
                    "alloc".into(),
                    Got::Frame {
                        t: v[v.len() - 1] as f32,
                    },
                )];
            }
        }
    }
    let scene = match Scene::from_toml(&case.toml, "fuzz case") {
        Ok(s) => s,
        Err(e) => {
            let e = waterlight::Error::from(e);
            return vec![("load".into(), error_got(&e))];
        }
    };
    let mut out = Vec::new();
    match case.run {
        Run::Gpu => {
            out.push(("render".into(), render_got(ctx, &scene)));
            if scene.animation.is_some() {
                let frame =
                    waterlight::surface_caustics::animate::Animation::new(&scene).and_then(|mut a| a.scene_at(1));
                out.push((
                    "frame 1 of the animation".into(),
                    match frame {
                        Ok(s) => Got::Frame { t: s.surface.time },
                        Err(e) => error_got(&e),
                    },
                ));
            }
        }
        Run::GpuAndReference => {
            out.push(("render".into(), render_got(ctx, &scene)));
            let r = waterlight::reference::render(&scene, waterlight::sea_colour::Scattering::Double, false);
            out.push((
                "reference".into(),
                match r {
                    Ok((image, spectral)) => Got::Image {
                        width: image.width,
                        height: image.height,
                        mean: image.mean(),
                        non_finite: image.non_finite_pixels() + spectral.iter().filter(|v| !v.is_finite()).count(),
                    },
                    Err(e) => error_got(&e),
                },
            ));
        }
        Run::Frames(n) => match waterlight::surface_caustics::animate::Animation::new(&scene) {
            Err(e) => out.push(("animation".into(), error_got(&e))),
            Ok(mut a) => {
                for k in 0..n {
                    let got = match a.scene_at(k) {
                        Ok(s) => render_got(ctx, &s),
                        Err(e) => error_got(&e),
                    };
                    let stop = matches!(got, Got::Error { .. });
                    out.push((format!("frame {k}"), got));
                    if stop {
                        break;
                    }
                }
            }
        },
        Run::Fault(_) => unreachable!("faults return above"),
    }
    out
}

/// Checks what a case gave against what it must give: a line saying what happened, or why
/// it fails.
pub fn judge(case: &Case, steps: &[(String, Got)], width: usize, height: usize) -> Result<String, String> {
    let mut said = Vec::new();
    for (what, got) in steps {
        match got {
            Got::Image {
                width: w,
                height: h,
                mean,
                non_finite,
            } => {
                if *non_finite > 0 {
                    return Err(format!("{what}: {non_finite} NaN or infinite values in the image"));
                }
                if (*w, *h) != (width, height) && width > 0 {
                    return Err(format!("{what}: a {w}x{h} image for a {width}x{height} scene"));
                }
                match &case.expect {
                    Expect::Refused { why, .. } => {
                        return Err(format!(
                            "{what}: rendered (mean {mean:?}) a scene that must be refused ({})",
                            why.join("; ")
                        ))
                    }
                    _ => said.push(format!("{what}: {w}x{h}, mean {mean:.3?}")),
                }
            }
            Got::Frame { t } => {
                if !t.is_finite() {
                    return Err(format!("{what}: the frame's time t = {t}"));
                }
                said.push(format!("{what}: t = {t}"));
            }
            Got::Error { msg, kind } => {
                match kind {
                    ErrKind::NonFinite => return Err(format!("{what}: NaN pixels: {msg}")),
                    ErrKind::Unclean => return Err(format!("{what}: an error that names no key: {msg}")),
                    ErrKind::Clean => {}
                }
                let keys_ok = |keys: &[String]| keys.is_empty() || keys.iter().any(|k| msg.contains(k.as_str()));
                match &case.expect {
                    Expect::Finite => return Err(format!("{what}: refused a scene that must render: {msg}")),
                    Expect::Either => {}
                    Expect::Refused {
                        keys, estimate, forbid, ..
                    } => {
                        if !keys_ok(keys) {
                            return Err(format!("{what}: refused without naming {}: {msg}", keys.join(" or ")));
                        }
                        if *estimate && !has_estimate(msg) {
                            return Err(format!("{what}: refused without a memory estimate: {msg}"));
                        }
                        if let Some(f) = forbid.iter().find(|f| msg.contains(f.as_str())) {
                            return Err(format!("{what}: the message offers {f}: {msg}"));
                        }
                    }
                    Expect::FiniteOrRefused { keys, estimate } => {
                        if !keys_ok(keys) {
                            return Err(format!("{what}: refused without naming {}: {msg}", keys.join(" or ")));
                        }
                        if *estimate && !has_estimate(msg) {
                            return Err(format!("{what}: refused without a memory estimate: {msg}"));
                        }
                    }
                }
                said.push(format!("{what}: refused: {msg}"));
                // Nothing after a refusal of the scene itself.
                if what == "load" {
                    break;
                }
            }
        }
    }
    Ok(said.join(" | "))
}

// ---------------------------------------------------------------------------------------------
// The worker (child process) and the parent that runs it

/// A panic's message and place, kept by the worker's panic hook.
pub static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

/// The child process's entry point, for each binary's `worker` test: does nothing unless run
/// by [`run_cases`] with `WATERLIGHT_FUZZ_JOB` set; `cases` turns the job's words into the
/// cases and the range of them to run.
pub fn worker(cases: impl FnOnce(&[&str]) -> (Vec<Case>, usize, usize)) {
    let Ok(job) = std::env::var(JOB_ENV) else {
        return;
    };
    let words: Vec<&str> = job.split_whitespace().collect();
    let (cases, from, to) = cases(&words);
    std::panic::set_hook(Box::new(|info| {
        let place = info.location().map(|l| format!(" at {l}")).unwrap_or_default();
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".into());
        *LAST_PANIC.lock().unwrap_or_else(|e| e.into_inner()) = Some(format!("{msg}{place}"));
    }));
    let ctx = crate::common::ctx();
    let say = |v: serde_json::Value| {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "{TAG}{v}");
        let _ = out.flush();
    };
    for (i, case) in cases.iter().enumerate().take(to).skip(from) {
        say(serde_json::json!({"ev": "start", "i": i}));
        let t0 = Instant::now();
        let (w, h) = image_size(&case.toml);
        let verdict = match std::panic::catch_unwind(AssertUnwindSafe(|| attempt(&ctx, case))) {
            Ok(steps) => judge(case, &steps, w, h),
            Err(_) => {
                let p = LAST_PANIC.lock().unwrap_or_else(|e| e.into_inner()).take();
                Err(format!("panic: {}", p.unwrap_or_default()))
            }
        };
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        let (ok, text) = match verdict {
            Ok(t) => (true, t),
            Err(t) => (false, t),
        };
        say(serde_json::json!({"ev": "done", "i": i, "ok": ok, "text": text, "ms": ms}));
    }
    say(serde_json::json!({"ev": "end"}));
}

/// The image size the scene file asks for (0 when it does not parse).
pub fn image_size(text: &str) -> (usize, usize) {
    let v: Value = match toml::from_str(text) {
        Ok(v) => v,
        Err(_) => return (0, 0),
    };
    let get = |k: &str, d: i64| {
        v.get("image")
            .and_then(|i| i.get(k))
            .map_or(Some(d), |x| x.as_integer())
            .unwrap_or(0)
    };
    (get("width", 640).max(0) as usize, get("height", 480).max(0) as usize)
}

/// One case's result as the parent saw it.
pub struct Outcome {
    pub ok: bool,
    pub text: String,
    pub ms: f64,
}

/// Runs `cases[0..n]` of a job in worker processes: `job(from)` gives the job text for a
/// worker starting at case `from`. A worker that dies or runs over `limit` in a case fails
/// that case; the next worker starts after it.
pub fn run_cases(n: usize, job: impl Fn(usize) -> String, limit: Duration) -> Vec<Outcome> {
    let exe = std::env::current_exe().unwrap();
    let mut results: Vec<Option<Outcome>> = (0..n).map(|_| None).collect();
    let mut from = 0;
    while from < n {
        let mut child = Command::new("sh")
            .arg("-c")
            .arg(format!("ulimit -v {WORKER_MEMORY_KIB} && exec \"$0\" \"$@\""))
            .arg(&exe)
            .args(["worker", "--exact", "--nocapture", "--test-threads=1"])
            .env(JOB_ENV, job(from))
            .env("RUST_BACKTRACE", "0")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the test binary as a worker");
        let (tx, rx) = mpsc::channel();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if let Some(json) = line.find(TAG).map(|k| &line[k + TAG.len()..]) {
                    if tx.send(json.to_string()).is_err() {
                        break;
                    }
                }
            }
        });
        let stderr = Arc::new(Mutex::new(String::new()));
        let sink = stderr.clone();
        let mut pipe = child.stderr.take().unwrap();
        let drain = std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(k) = pipe.read(&mut buf) {
                if k == 0 {
                    break;
                }
                let mut s = sink.lock().unwrap();
                s.push_str(&String::from_utf8_lossy(&buf[..k]));
                if s.len() > 8192 {
                    let cut = s.len() - 4096;
                    let cut = (cut..s.len()).find(|&c| s.is_char_boundary(c)).unwrap_or(cut);
                    s.replace_range(..cut, "…");
                }
            }
        });
        let mut current: Option<(usize, Instant)> = None;
        let mut ended = false;
        let started_at = from;
        let mut last_line = Instant::now();
        loop {
            match rx.recv_timeout(limit) {
                Ok(line) => {
                    last_line = Instant::now();
                    let v: serde_json::Value = serde_json::from_str(&line).unwrap();
                    let i = v["i"].as_u64().unwrap_or(0) as usize;
                    match v["ev"].as_str() {
                        Some("start") => current = Some((i, Instant::now())),
                        Some("done") => {
                            results[i] = Some(Outcome {
                                ok: v["ok"].as_bool().unwrap_or(false),
                                text: v["text"].as_str().unwrap_or("").to_string(),
                                ms: v["ms"].as_f64().unwrap_or(0.0),
                            });
                            current = None;
                            from = i + 1;
                        }
                        _ => {
                            ended = true;
                            break;
                        }
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if current.is_none() && last_line.elapsed() > 2 * limit {
                        let _ = child.kill();
                        let _ = child.wait();
                        panic!("the worker said nothing for {:?} outside any case", last_line.elapsed());
                    }
                    if let Some((i, t0)) = current {
                        let _ = child.kill();
                        results[i] = Some(Outcome {
                            ok: false,
                            text: format!("hang: no result after {:.0} s (killed)", t0.elapsed().as_secs_f64()),
                            ms: t0.elapsed().as_secs_f64() * 1e3,
                        });
                        from = i + 1;
                        break;
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
        }
        let status = child.wait().unwrap();
        let _ = drain.join();
        if ended {
            // The worker ran its range; the next starts after it.
            assert!(from > started_at, "a worker from case {started_at} ran no case");
            continue;
        }
        let tail = stderr.lock().unwrap().trim().to_string();
        match current {
            Some((i, t0)) if results[i].is_none() => {
                results[i] = Some(Outcome {
                    ok: false,
                    text: format!("the worker died ({status}) in this case; its stderr: {tail}"),
                    ms: t0.elapsed().as_secs_f64() * 1e3,
                });
                from = i + 1;
            }
            Some(_) => {}
            None => panic!("the worker died ({status}) outside any case (from case {from}); its stderr:\n{tail}"),
        }
    }
    results
        .into_iter()
        .map(|r| {
            r.unwrap_or(Outcome {
                ok: false,
                text: "not run".into(),
                ms: 0.0,
            })
        })
        .collect()
}

/// Where failing cases' scene files go.
pub fn failure_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz_scenes");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Fails with every failing case, its mutation and its scene (also written to a file).
pub fn report(title: &str, file_stem: &str, cases: &[Case], outcomes: &[Outcome]) {
    let dir = failure_dir();
    // The last run's failures of this test go; this run's are written below.
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with(&format!("{file_stem}-")) && name.ends_with(".toml") {
            let _ = std::fs::remove_file(e.path());
        }
    }
    let mut text = String::new();
    let mut failed = 0;
    for (i, (c, o)) in cases.iter().zip(outcomes).enumerate() {
        if o.ok {
            continue;
        }
        failed += 1;
        let path = dir.join(format!("{file_stem}-{i:03}.toml"));
        std::fs::write(&path, &c.toml).unwrap();
        let show_scene = failed <= 25;
        let f = path.display();
        let shows = match c.run {
            Run::GpuAndReference => format!("waterlight render {f} -o out.png; waterlight reference {f} --exr ref.exr"),
            Run::Frames(n) => format!("waterlight render {f} --frames 0..{n} -o out_{{}}.png"),
            Run::Gpu | Run::Fault(_) => format!("waterlight render {f} -o out.png"),
        };
        text.push_str(&format!(
            "\n#{i} {}  [{:.0} ms]\n  FAIL: {}\n  shown by: {shows}\n",
            c.label, o.ms, o.text
        ));
        if show_scene {
            text.push_str(&format!("---\n{}---\n", c.toml));
        }
    }
    let slow: Vec<String> = cases
        .iter()
        .zip(outcomes)
        .enumerate()
        .filter(|(_, (_, o))| o.ms > SLOW.as_secs_f64() * 1e3)
        .map(|(i, (c, o))| format!("#{i} {} {:.1} s", c.label, o.ms / 1e3))
        .collect();
    let total: f64 = outcomes.iter().map(|o| o.ms).sum();
    eprintln!(
        "{title}: {} cases, {} failed, {:.1} s in cases; slow (> {} s): {}",
        cases.len(),
        failed,
        total / 1e3,
        SLOW.as_secs(),
        if slow.is_empty() {
            "none".into()
        } else {
            slow.join(", ")
        }
    );
    // What each passing case gave, where they are few enough to read (the corpus).
    if cases.len() <= 50 {
        for (i, (c, o)) in cases.iter().zip(outcomes).enumerate() {
            if o.ok {
                eprintln!("  ok #{i} {}: {}", c.label, o.text);
            }
        }
    }
    assert!(
        failed == 0,
        "{title}: {failed} of {} cases failed (slow: {}):{text}",
        cases.len(),
        if slow.is_empty() {
            "none".into()
        } else {
            slow.join(", ")
        }
    );
}

// ---------------------------------------------------------------------------------------------
// TOML values: paths, a small deterministic PRNG

#[derive(Clone, Debug, PartialEq)]
pub enum Seg {
    Key(String),
    Idx(usize),
}

pub fn key(k: &str) -> Seg {
    Seg::Key(k.to_string())
}

pub fn path_of(dotted: &str) -> Vec<Seg> {
    dotted.split('.').map(key).collect()
}

/// `surface.waves[0].wavelength`
pub fn path_str(p: &[Seg]) -> String {
    let mut s = String::new();
    for seg in p {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Idx(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The schema names of a path: with every index as `[]`, and with all but the last as `[]`.
pub fn schema_names(p: &[Seg]) -> [String; 2] {
    let all = path_str(p)
        .split('[')
        .map(|part| match part.find(']') {
            Some(j) => format!("[]{}", &part[j + 1..]),
            None => part.to_string(),
        })
        .collect::<String>();
    let mut last = all.clone();
    if let Some(Seg::Idx(i)) = p.last() {
        last.truncate(last.len() - 2);
        last.push_str(&format!("[{i}]"));
    }
    [last, all]
}

pub fn get<'a>(v: &'a Value, p: &[Seg]) -> Option<&'a Value> {
    p.iter().try_fold(v, |cur, s| match (s, cur) {
        (Seg::Key(k), Value::Table(t)) => t.get(k),
        (Seg::Idx(i), Value::Array(a)) => a.get(*i),
        _ => None,
    })
}

pub fn get_mut<'a>(v: &'a mut Value, p: &[Seg]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in p {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Seg::Idx(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// Sets the value at `p`, creating the last key in an existing table.
pub fn set(v: &mut Value, p: &[Seg], x: Value) -> bool {
    let (last, parent) = p.split_last().unwrap();
    match (get_mut(v, parent), last) {
        (Some(Value::Table(t)), Seg::Key(k)) => {
            t.insert(k.clone(), x);
            true
        }
        (Some(Value::Array(a)), Seg::Idx(i)) if *i < a.len() => {
            a[*i] = x;
            true
        }
        _ => false,
    }
}

pub fn remove(v: &mut Value, p: &[Seg]) -> bool {
    let (last, parent) = p.split_last().unwrap();
    match (get_mut(v, parent), last) {
        (Some(Value::Table(t)), Seg::Key(k)) => t.remove(k).is_some(),
        (Some(Value::Array(a)), Seg::Idx(i)) if *i < a.len() => {
            a.remove(*i);
            true
        }
        _ => false,
    }
}

/// Every node under the root, as paths.
pub fn nodes(v: &Value) -> Vec<Vec<Seg>> {
    fn walk(v: &Value, p: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
        match v {
            Value::Table(t) => {
                for (k, x) in t {
                    p.push(key(k));
                    out.push(p.clone());
                    walk(x, p, out);
                    p.pop();
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    p.push(Seg::Idx(i));
                    out.push(p.clone());
                    walk(x, p, out);
                    p.pop();
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(v, &mut Vec::new(), &mut out);
    out
}

/// The text of a value, to see later whether it is still what a mutation wrote.
pub fn snapshot(v: Option<&Value>) -> String {
    v.map_or("<absent>".into(), |x| x.to_string())
}

/// SplitMix64 (Steele, Lea & Flood 2014).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        let mut r = Rng(seed);
        r.next();
        r
    }

    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

pub fn num(x: f64) -> Value {
    Value::Float(x)
}

pub fn arr(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| num(x)).collect())
}

pub fn table(pairs: Vec<(&str, Value)>) -> Value {
    Value::Table(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
}

pub fn text(s: &str) -> Value {
    Value::String(s.to_string())
}

pub fn preset_value(name: &str) -> Value {
    let p = presets::find(name).unwrap_or_else(|| panic!("preset {name}"));
    toml::from_str(p.toml).unwrap()
}
