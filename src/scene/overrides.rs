//! `-D key=value`: a scene key set from the command line, as Mitsuba's `-D`. The value replaces
//! (or adds) that key in the scene file's TOML before validation, so it is checked exactly as
//! the file's own values are, and an error in it names the key and the `-D` that gave it.
//!
//! Keys are dotted paths through the file's tables: `sun.zenith_deg`, `surface.ripples.damping`.
//! An element of an array, `[[objects]]` included, is addressed by its index, `objects.0.position`
//! or `objects[0].position` (as the scene's errors spell keys); the element must exist.
use toml::Value;

/// One step of a dotted key: a table's key or an array's index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Step {
    /// A key of a table.
    Key(String),
    /// An element of an array.
    Index(usize),
}

/// A dotted key, `sun.zenith_deg`, `objects.0.position` or `objects[0].rotation_deg[1]`, as steps.
pub(crate) fn parse_key(key: &str) -> Result<Vec<Step>, String> {
    let bad = |why: &str| Err(format!("key `{key}`: {why}"));
    if key.is_empty() {
        return Err("an empty key".into());
    }
    let mut steps = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() && rest.is_empty() {
            return bad("an empty part between dots");
        }
        if !name.is_empty() {
            if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return bad("each part is letters, digits, `_` or `-`");
            }
            steps.push(match name.parse::<usize>() {
                Ok(i) if name.bytes().all(|b| b.is_ascii_digit()) => Step::Index(i),
                _ => Step::Key(name.to_string()),
            });
        }
        while let Some(inner) = rest.strip_prefix('[') {
            let Some((index, after)) = inner.split_once(']') else {
                return bad("a `[` without its `]`");
            };
            match index.parse::<usize>() {
                Ok(i) if index.bytes().all(|b| b.is_ascii_digit()) => steps.push(Step::Index(i)),
                _ => return bad("an array index is a number, `[0]`"),
            }
            rest = after;
        }
        if !rest.is_empty() {
            return bad("text after `]`");
        }
    }
    if !matches!(steps.first(), Some(Step::Key(_))) {
        return bad("it starts with a table's key, not an index");
    }
    Ok(steps)
}

/// Steps written as the scene's errors write keys: `objects[0].rotation_deg[1]`.
fn show(steps: &[Step]) -> String {
    let mut s = String::new();
    for step in steps {
        match step {
            Step::Key(k) if s.is_empty() => s.push_str(k),
            Step::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The TOML type of `v` for messages: "an integer", "a table".
fn kind(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// Sets `value` at `path` under `at` (whose own path is `done`). With `append`, an index one
/// past an array's end adds an element and a missing key on the way makes the table or array
/// the next step needs (the filled-in scene is built so); without, only an existing element
/// can be indexed.
fn set(at: &mut Value, done: &[Step], path: &[Step], value: Value, append: bool) -> Result<(), String> {
    let Some((step, rest)) = path.split_first() else {
        *at = value;
        return Ok(());
    };
    let here = [done, std::slice::from_ref(step)].concat();
    let empty_for = |next: Option<&Step>| match next {
        Some(Step::Index(_)) => Value::Array(Vec::new()),
        _ => Value::Table(toml::Table::new()),
    };
    match (step, at) {
        (Step::Key(k), Value::Table(t)) => {
            if rest.is_empty() {
                t.insert(k.clone(), value);
                return Ok(());
            }
            if !t.contains_key(k) {
                if !append && matches!(rest.first(), Some(Step::Index(_))) {
                    return Err(format!("there is no array `{}` to index", show(&here)));
                }
                t.insert(k.clone(), empty_for(rest.first()));
            }
            let next = t.get_mut(k).expect("inserted above when missing");
            set(next, &here, rest, value, append)
        }
        (Step::Index(i), Value::Array(a)) => {
            if *i == a.len() && append {
                a.push(empty_for(rest.first()));
            }
            let n = a.len();
            match a.get_mut(*i) {
                Some(next) => set(next, &here, rest, value, append),
                None => Err(format!(
                    "`{}` has {n} element{} (indices from 0), no [{i}]",
                    show(done),
                    if n == 1 { "" } else { "s" }
                )),
            }
        }
        (Step::Key(_), v) => Err(format!("`{}` is {}, not a table", show(done), kind(v))),
        (Step::Index(_), v) => Err(format!("`{}` is {}, not an array", show(done), kind(v))),
    }
}

/// Sets `value` at the dotted `key` of `table`, making the tables and array elements on the way
/// (one past an array's end appends): how validation records the scene it read.
pub(crate) fn record(table: &mut toml::Table, key: &str, value: Value) -> Result<(), String> {
    let path = parse_key(key)?;
    let mut root = Value::Table(std::mem::take(table));
    let r = set(&mut root, &[], &path, value, true);
    if let Value::Table(t) = root {
        *table = t;
    }
    r
}

/// A scene key set from the command line (`-D key=value`, or `--size`'s width and height).
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// How messages name it: `-D sun.zenith_deg=50`, `--size 320x240`.
    shown: String,
    path: Vec<Step>,
    value: Value,
}

impl Override {
    /// `key=value` as given to `-D`. The value is TOML (`50`, `2.5`, `true`, `"text"`,
    /// `[1, 2, 3]`, `{ zenith_deg = 50 }`); a bare word that is not TOML is a string, so
    /// `water.type=custom` needs no quotes. Fails (a usage error) without `=`, with an empty or
    /// malformed key, or with a value that starts as TOML (`[`, `{`, a quote) and is not.
    pub fn parse(arg: &str) -> Result<Override, String> {
        let Some((key, text)) = arg.split_once('=') else {
            return Err("expected KEY=VALUE, e.g. sun.zenith_deg=50".into());
        };
        let key = key.trim();
        let path = parse_key(key)?;
        let value = match parse_value(text.trim()) {
            Ok(v) => v,
            Err(e) if text.trim_start().starts_with(['[', '{', '"', '\'']) => {
                return Err(format!("the value is not TOML: {}", e.replace('\n', "; ")));
            }
            Err(_) => Value::String(text.trim().to_string()),
        };
        Ok(Override {
            shown: format!("-D {key}={}", text.trim()),
            path,
            value,
        })
    }

    /// An override named `shown` in messages (`--size 320x240`) that sets `key` to `value`.
    pub fn new(shown: impl Into<String>, key: &str, value: impl Into<Value>) -> Result<Override, String> {
        Ok(Override {
            shown: shown.into(),
            path: parse_key(key)?,
            value: value.into(),
        })
    }

    /// How messages name it: `-D sun.zenith_deg=50`.
    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// Sets the value in a scene file's `table`. Fails, saying why, where the key goes through
    /// a value that is not a table, or indexes an element that the array lacks.
    pub(crate) fn apply(&self, table: &mut toml::Table) -> Result<(), String> {
        let mut root = Value::Table(std::mem::take(table));
        let r = set(&mut root, &[], &self.path, self.value.clone(), false);
        if let Value::Table(t) = root {
            *table = t;
        }
        r
    }

    /// Whether an error about `key` (as the scene's errors spell keys) is about this override's
    /// value: the key lies under the override's, or the override's under it. Indices are
    /// compared only where both give one (`objects.position` in a `[[objects]]` entry).
    pub(crate) fn covers(&self, key: &str) -> bool {
        let Ok(other) = parse_key(key) else { return false };
        let keys = |p: &[Step]| -> Vec<String> {
            p.iter()
                .filter_map(|s| match s {
                    Step::Key(k) => Some(k.clone()),
                    Step::Index(_) => None,
                })
                .collect()
        };
        let has_index = |p: &[Step]| p.iter().any(|s| matches!(s, Step::Index(_)));
        if has_index(&self.path) && has_index(&other) {
            other.starts_with(&self.path) || self.path.starts_with(&other)
        } else {
            let (a, b) = (keys(&self.path), keys(&other));
            b.starts_with(&a) || a.starts_with(&b)
        }
    }
}

/// One TOML value, as it would stand after `key = ` in a file.
fn parse_value(text: &str) -> Result<Value, String> {
    use serde::Deserialize;
    Value::deserialize(toml::de::ValueDeserializer::new(text)).map_err(|e| e.message().trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_values_parse() {
        let o = Override::parse("objects[0].rotation_deg.2=-30").unwrap();
        assert_eq!(
            o.path,
            [
                Step::Key("objects".into()),
                Step::Index(0),
                Step::Key("rotation_deg".into()),
                Step::Index(2)
            ]
        );
        assert_eq!(o.value, Value::Integer(-30));
        assert_eq!(Override::parse("a.b=2.5").unwrap().value, Value::Float(2.5));
        assert_eq!(
            Override::parse("water.type=custom").unwrap().value,
            Value::String("custom".into())
        );
        assert_eq!(Override::parse("x=\"1\"").unwrap().value, Value::String("1".into()));
        assert_eq!(
            Override::parse("p=[1, 2.5]").unwrap().value,
            Value::Array(vec![Value::Integer(1), Value::Float(2.5)])
        );
        for bad in [
            "sun", "=3", "a..b=1", "0.a=1", "a[x]=1", "a[1=1", "a b=1", "p=[1, 2", "s=\"open",
        ] {
            assert!(Override::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn apply_replaces_adds_and_refuses() {
        let mut t: toml::Table = "[sun]\nzenith_deg = 30\n[[objects]]\nmodel = \"teapot\"\n"
            .parse()
            .unwrap();
        Override::parse("sun.zenith_deg=50").unwrap().apply(&mut t).unwrap();
        Override::parse("image.width=32").unwrap().apply(&mut t).unwrap();
        Override::parse("objects.0.scale=2").unwrap().apply(&mut t).unwrap();
        assert_eq!(t["sun"]["zenith_deg"].as_integer(), Some(50));
        assert_eq!(t["image"]["width"].as_integer(), Some(32));
        assert_eq!(t["objects"][0]["scale"].as_integer(), Some(2));
        let e = Override::parse("objects.1.scale=2").unwrap().apply(&mut t).unwrap_err();
        assert!(e.contains("`objects` has 1 element") && e.contains("no [1]"), "{e}");
        let e = Override::parse("sun.zenith_deg.x=1")
            .unwrap()
            .apply(&mut t)
            .unwrap_err();
        assert!(e.contains("`sun.zenith_deg` is an integer, not a table"), "{e}");
        let e = Override::parse("bottom.albedo_spectrum.0=1")
            .unwrap()
            .apply(&mut t)
            .unwrap_err();
        assert!(e.contains("no array `bottom.albedo_spectrum`"), "{e}");
    }

    #[test]
    fn covers_keys_under_and_over_it() {
        let o = Override::parse("objects.0.rotation_deg=[0, 0, 9]").unwrap();
        assert!(o.covers("objects[0].rotation_deg[1]"));
        assert!(o.covers("objects.rotation_deg"));
        assert!(o.covers("objects"));
        assert!(!o.covers("objects[1].rotation_deg[1]"));
        assert!(!o.covers("objects[0].scale"));
        assert!(Override::parse("sun={}").unwrap().covers("sun.zenith_deg"));
        assert!(!Override::parse("sun.azimuth_deg=1").unwrap().covers("sun.zenith_deg"));
    }

    #[test]
    fn record_appends_elements() {
        let mut t = toml::Table::new();
        for (k, v) in [
            ("s.cells[0]", 1),
            ("s.cells[1]", 2),
            ("o[0].a", 3),
            ("o[1].a", 4),
            ("b.p[0][0]", 5),
            ("b.p[0][1]", 6),
        ] {
            record(&mut t, k, Value::Integer(v)).unwrap();
        }
        assert_eq!(toml::to_string(&t).unwrap().matches("[[o]]").count(), 2);
        assert_eq!(t["s"]["cells"].as_array().map(Vec::len), Some(2));
        assert!(record(&mut t, "o[5].a", Value::Integer(0)).is_err());
    }
}
