//! The named presets shipped in `assets/scenes/`, embedded in the binary.

/// One preset: its name (the file stem) and TOML text.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    pub name: &'static str,
    pub toml: &'static str,
}

macro_rules! preset {
    ($name:literal) => {
        Preset {
            name: $name,
            toml: include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/", $name, ".toml")),
        }
    };
}

/// Every preset, in the order `waterlight list` prints them.
pub static PRESETS: &[Preset] = &[
    preset!("surface"),
    preset!("fig3a"),
    preset!("fig3b"),
    preset!("fig3c"),
    preset!("fig8a"),
    preset!("fig8b"),
    preset!("fig12a"),
    preset!("fig12b"),
];

pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

pub fn names() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.name).collect()
}

/// The `description = "…"` line of a preset, for listings.
pub fn description(p: &Preset) -> String {
    p.toml
        .lines()
        .find_map(|l| l.strip_prefix("description = \""))
        .map(|d| d.trim_end_matches('"').to_string())
        .unwrap_or_default()
}
