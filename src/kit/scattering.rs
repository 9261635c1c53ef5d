//! `--scattering`: which orders of scattering in the water the image contains (§3 renders
//! them; the other sections have no in-water scattering orders to choose).
//!
//! The thesis stops at the second order (`double`, the thesis method's default). The
//! corrected method (`method = "corrected"`) adds the orders beyond it from a table of the
//! water's own Monte Carlo (`sea_colour/higher.rs`): `all`, its default. `all` is refused in
//! the thesis method, and by the deterministic reference (which has orders 1 and 2; all orders
//! are `reference --multiple`).
use crate::scene::Method;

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
    /// Every order: single + second + the orders beyond (the corrected method only).
    All,
}

impl Scattering {
    /// (single, second-order) weights of the image.
    pub fn weights(self) -> [f32; 2] {
        match self {
            Scattering::None => [0.0, 0.0],
            Scattering::Single => [1.0, 0.0],
            Scattering::Second => [0.0, 1.0],
            Scattering::Double | Scattering::All => [1.0, 1.0],
        }
    }

    /// Whether the image holds the orders beyond the second.
    pub fn higher(self) -> bool {
        self == Scattering::All
    }

    /// `method`'s default: `double` for the thesis, `all` corrected.
    pub fn default_for(method: Method) -> Scattering {
        match method {
            Method::Thesis => Scattering::Double,
            Method::Corrected => Scattering::All,
        }
    }

    /// `--scattering` under `method`: what was asked, else the method's default (`double`
    /// for the thesis, `all` corrected); `all` under the thesis method is an error.
    pub fn for_method(asked: Option<Scattering>, method: Method) -> Result<Scattering, crate::Error> {
        match (asked, method) {
            (Some(Scattering::All), Method::Thesis) => Err(crate::Error::Usage(
                "--scattering all: the thesis stops at the second order; the orders beyond it are the corrected method's (method = \"corrected\" or --method corrected)".into(),
            )),
            (Some(s), _) => Ok(s),
            (None, m) => Ok(Scattering::default_for(m)),
        }
    }
}
