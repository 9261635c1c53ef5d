//! Reading a scene: its TOML (a file's or a preset's), the command line's overrides set in it
//! (`-D key=value`, `--size`), then validation. An error in an overridden value names the
//! override after the file, with the message the value would get in the file.
use std::path::Path;

use super::overrides::Override;
use super::raw::RawScene;
use super::{build, parse, parse_text, Scene, SceneError};

/// A scene with the TOML it was read as: every key validation used, as given or defaulted (OBJ
/// and height-map paths absolute), so that [`Loaded::to_toml`] is a scene file that loads back
/// to the same scene.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The validated scene.
    pub scene: Scene,
    read: toml::Table,
}

impl Loaded {
    /// The scene as a scene file (TOML) with every default filled in. Numbers are written as
    /// read (shortest round-trip decimals), so the file loads back to the same scene.
    pub fn to_toml(&self) -> Result<String, SceneError> {
        toml::to_string(&self.read).map_err(|e| SceneError::Parse {
            file: format!("scene `{}` as read", self.scene.name),
            message: e.to_string(),
        })
    }
}

/// Reads the scene file at `path` (OBJ and height-map paths relative to its folder).
pub(super) fn read_file(path: &Path, overrides: &[Override]) -> Result<Loaded, SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        file: file.clone(),
        source,
    })?;
    read(&text, &file, path.parent(), overrides)
}

/// Parses `text` (named `file` in errors), sets `overrides` in it and validates it.
pub(super) fn read(
    text: &str,
    file: &str,
    base_dir: Option<&Path>,
    overrides: &[Override],
) -> Result<Loaded, SceneError> {
    let raw: RawScene = if overrides.is_empty() {
        parse(text, file)?
    } else {
        overridden(text, file, overrides)?
    };
    match build::build(raw, file, base_dir) {
        Ok((scene, read)) => Ok(Loaded { scene, read }),
        Err(e) if overrides.is_empty() => Err(e),
        Err(e) => Err(blame(e, text, file, base_dir, overrides)),
    }
}

/// The raw scene of `text` with `overrides` set in its table. An error at an overridden key
/// names the override; one the file has without them is the file's (with its line).
fn overridden(text: &str, file: &str, overrides: &[Override]) -> Result<RawScene, SceneError> {
    let mut table: toml::Table = parse(text, file)?;
    for o in overrides {
        o.apply(&mut table).map_err(|message| {
            SceneError::Override(Box::new(SceneError::Parse {
                file: format!("{file}: {}", o.shown()),
                message,
            }))
        })?;
    }
    // Parsed from text, not from the table, for the key of an error (the table's own
    // deserializer names none); that text's lines are not the file's, so none is printed.
    let merged = toml::to_string(&table).map_err(|e| by_all(file, overrides, e.to_string()))?;
    parse_text::<RawScene>(&merged).map_err(|f| {
        if let Some(o) = f.key.as_deref().and_then(|k| overrides.iter().find(|o| o.covers(k))) {
            return SceneError::Override(Box::new(SceneError::Parse {
                file: format!("{file}: {}", o.shown()),
                message: f.describe(false),
            }));
        }
        match parse_text::<RawScene>(text) {
            Err(own) if own.key == f.key => SceneError::Parse {
                file: file.to_string(),
                message: own.describe(true),
            },
            _ => by_all(file, overrides, f.describe(false)),
        }
    })
}

/// A validation error with overrides given: at an overridden key it names the override; the
/// same error as the file's without them is the file's; another names every override (the
/// file and they together make it).
fn blame(e: SceneError, text: &str, file: &str, base_dir: Option<&Path>, overrides: &[Override]) -> SceneError {
    let SceneError::Invalid {
        key, expected, found, ..
    } = e
    else {
        return e;
    };
    if let Some(o) = overrides.iter().find(|o| o.covers(&key)) {
        return SceneError::Override(Box::new(SceneError::Invalid {
            file: format!("{file}: {}", o.shown()),
            key,
            expected,
            found,
        }));
    }
    match parse::<RawScene>(text, file).and_then(|raw| build::build(raw, file, base_dir)) {
        Err(own) if matches!(&own, SceneError::Invalid { key: k, .. } if *k == key) => own,
        _ => SceneError::Override(Box::new(SceneError::Invalid {
            file: with_all(file, overrides),
            key,
            expected,
            found,
        })),
    }
}

/// The error `message` of the file with every override set in it.
fn by_all(file: &str, overrides: &[Override], message: String) -> SceneError {
    SceneError::Override(Box::new(SceneError::Parse {
        file: with_all(file, overrides),
        message,
    }))
}

/// `file with -D a=1, --size 32x24`.
fn with_all(file: &str, overrides: &[Override]) -> String {
    let shown: Vec<&str> = overrides.iter().map(Override::shown).collect();
    format!("{file} with {}", shown.join(", "))
}
