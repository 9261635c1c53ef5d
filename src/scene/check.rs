//! The range checks of scene values: raw numbers, integers, vectors and names, each error
//! naming the file, the key and what was expected. Every value checked is also recorded, as
//! given or defaulted: the scene as validation read it, which `--print-scene` prints.
use std::cell::RefCell;

use glam::Vec3;

use super::SceneError;

/// Range checks of one scene file's values, each error naming the file and the key, and the
/// record of every value they passed.
pub(super) struct Ctx<'a> {
    file: &'a str,
    read: RefCell<toml::Table>,
}

impl<'a> Ctx<'a> {
    /// The scene file (or the preset and its file) messages name.
    pub(super) fn file(&self) -> &str {
        self.file
    }

    /// Checks for the values of `file` (named in the errors).
    pub(super) fn new(file: &'a str) -> Ctx<'a> {
        Ctx {
            file,
            read: RefCell::new(toml::Table::new()),
        }
    }

    /// Records `value` as the one used for `key` (`objects[0].position`, as errors spell keys).
    pub(super) fn record(&self, key: &str, value: impl Into<toml::Value>) {
        let r = super::overrides::record(&mut self.read.borrow_mut(), key, value.into());
        debug_assert!(r.is_ok(), "recording `{key}`: {r:?}");
    }

    /// Records the file `path` (a model, a height map) for `key`, made absolute against the
    /// working folder: the scene as read then finds it from any folder.
    pub(super) fn record_path(&self, key: &str, path: &std::path::Path) {
        let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        self.record(key, abs.display().to_string());
    }

    /// Forgets the recorded table `key` (one the scene's pipeline does not use).
    pub(super) fn forget(&self, key: &str) {
        self.read.borrow_mut().remove(key);
    }

    /// Every value recorded, as a TOML table.
    pub(super) fn into_read(self) -> toml::Table {
        self.read.into_inner()
    }

    /// The error for `key`: what it takes and what it was given.
    pub(super) fn err(&self, key: &str, expected: impl Into<String>, found: impl ToString) -> SceneError {
        SceneError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            expected: expected.into(),
            found: found.to_string(),
        }
    }

    /// A finite number in [lo, hi] (open ends when `open`), or the default. The range is
    /// checked on the value as it is used, a 32-bit float: `1e-300` in (0, 1] rounds to 0 and
    /// is refused.
    pub(super) fn num(
        &self,
        key: &str,
        v: Option<f64>,
        default: f64,
        lo: f64,
        hi: f64,
        open: bool,
    ) -> Result<f32, SceneError> {
        let x = v.unwrap_or(default);
        let range = if open {
            format!("a number in ({lo}, {hi})")
        } else {
            format!("a number in [{lo}, {hi}]")
        };
        let inside =
            |x: f64, lo: f64, hi: f64| x.is_finite() && if open { x > lo && x < hi } else { x >= lo && x <= hi };
        if !inside(x, lo, hi) {
            return Err(self.err(key, range, short(x)));
        }
        let y = x as f32;
        if !inside(f64::from(y), f64::from(lo as f32), f64::from(hi as f32)) {
            return Err(self.err(
                key,
                format!(
                    "{range} as a 32-bit float, the precision it is used at ({} rounds to {})",
                    short(x),
                    short(f64::from(y))
                ),
                short(x),
            ));
        }
        self.record(key, x);
        Ok(y)
    }

    /// An integer in lo..=hi, or the default.
    pub(super) fn int(&self, key: &str, v: Option<i64>, default: i64, lo: i64, hi: i64) -> Result<usize, SceneError> {
        let x = v.unwrap_or(default);
        if x < lo || x > hi {
            return Err(self.err(key, format!("an integer in {lo}..={hi}"), x));
        }
        self.record(key, x);
        Ok(x as usize)
    }

    /// Three finite coordinates, metres, |x| ≤ 1e6.
    pub(super) fn vec3(&self, key: &str, v: [f64; 3]) -> Result<Vec3, SceneError> {
        if v.iter().any(|x| !x.is_finite() || x.abs() > 1e6) {
            return Err(self.err(key, "three finite numbers (metres, |x| ≤ 1e6)", format!("{v:?}")));
        }
        self.record(key, v.to_vec());
        Ok(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
    }

    /// One of `allowed`, or the default.
    pub(super) fn choice<'s>(
        &self,
        key: &str,
        v: Option<&'s str>,
        default: &'s str,
        allowed: &[&str],
    ) -> Result<&'s str, SceneError> {
        let s = v.unwrap_or(default);
        if !allowed.contains(&s) {
            return Err(self.err(
                key,
                format!(
                    "one of {}",
                    allowed
                        .iter()
                        .map(|a| format!("\"{a}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                format!("\"{s}\""),
            ));
        }
        self.record(key, s);
        Ok(s)
    }
}

/// A number as a reader writes it: `1e-300`, not three hundred zeros.
pub(super) fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e9).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}
