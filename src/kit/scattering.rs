//! `--scattering`: which orders of scattering in the water the image contains (§3 renders
//! them; the other sections have no in-water scattering orders to choose).

/// Which orders of scattering in the water the image contains (`--scattering`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scattering {
    /// No scattering in the water (surface reflection and the floor only).
    None,
    /// Single scattering only.
    Single,
    /// Second-order scattering only.
    Second,
    /// Single + second order (the thesis's image).
    #[default]
    Double,
}

impl Scattering {
    /// (single, second-order) weights of the image.
    pub fn weights(self) -> [f32; 2] {
        match self {
            Scattering::None => [0.0, 0.0],
            Scattering::Single => [1.0, 0.0],
            Scattering::Second => [0.0, 1.0],
            Scattering::Double => [1.0, 1.0],
        }
    }
}
