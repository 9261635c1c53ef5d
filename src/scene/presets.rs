//! The named presets shipped in `assets/scenes/`, embedded in the binary.

/// One preset: its name (the file stem) and TOML text.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// The preset's name, its file's stem (`fig3a`).
    pub name: &'static str,
    /// The scene file's text.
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

/// The preset named `name`, None if there is none.
pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// Every preset's name, in [`PRESETS`]'s order.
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
