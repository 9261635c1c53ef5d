//! The scene file as written (TOML), before validation. Every table denies unknown fields.
//! Units: metres, m⁻¹, degrees, W m⁻² nm⁻¹ (irradiance), W m⁻² sr⁻¹ nm⁻¹ (radiance).
use serde::Deserialize;

/// Fixed-length arrays with exactly their length: serde's `[T; N]` takes the first N elements
/// of a longer TOML array and ignores the rest, whatever their type.
mod exact {
    use serde::de::Error;
    use serde::{Deserialize, Deserializer};

    struct Exact<T, const N: usize>([T; N]);

    impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let v = Vec::<T>::deserialize(d)?;
            let n = v.len();
            let expected = format!("an array of exactly {N} elements");
            v.try_into()
                .map(Exact)
                .map_err(|_| D::Error::invalid_length(n, &expected.as_str()))
        }
    }

    pub(crate) fn req<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
        d: D,
    ) -> Result<[T; N], D::Error> {
        Exact::deserialize(d).map(|e| e.0)
    }

    pub(crate) fn opt<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<[T; N]>, D::Error> {
        Option::<Exact<T, N>>::deserialize(d).map(|o| o.map(|e| e.0))
    }

    pub(crate) fn opt_vec<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<Vec<[T; N]>>, D::Error> {
        Option::<Vec<Exact<T, N>>>::deserialize(d).map(|o| o.map(|v| v.into_iter().map(|e| e.0).collect()))
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    pub(crate) name: Option<String>,
    pub(crate) description: Option<String>,
    pub(crate) pipeline: Option<String>,
    pub(crate) method: Option<String>,
    pub(crate) image: Option<RawImage>,
    pub(crate) camera: RawCamera,
    pub(crate) sun: Option<RawSun>,
    pub(crate) sky: Option<RawSky>,
    pub(crate) water: Option<RawWater>,
    pub(crate) surface: Option<RawSurface>,
    pub(crate) bottom: Option<RawBottom>,
    pub(crate) spectrum: Option<RawSpectrum>,
    pub(crate) sea_colour: Option<RawSeaColour>,
    pub(crate) underwater: Option<RawUnderwater>,
    pub(crate) surface_caustics: Option<RawSurfaceCaustics>,
    pub(crate) animation: Option<RawAnimation>,
    pub(crate) objects: Option<Vec<RawObject>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawUnderwater {
    pub(crate) planes: Option<i64>,
    pub(crate) spacing: Option<f64>,
    pub(crate) shadow_map: Option<i64>,
    pub(crate) phase_at: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSurfaceCaustics {
    pub(crate) planes: Option<i64>,
    pub(crate) spacing: Option<f64>,
    pub(crate) slice_size: Option<i64>,
    pub(crate) floor_size: Option<i64>,
    pub(crate) reflection_planes: Option<i64>,
    pub(crate) reflected_planes: Option<i64>,
    pub(crate) reflected_spacing: Option<f64>,
    pub(crate) shadow_map: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAnimation {
    pub(crate) fps: Option<f64>,
    pub(crate) frames: Option<i64>,
    pub(crate) drop: Option<RawDrop>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDrop {
    pub(crate) object: Option<i64>,
    pub(crate) height: Option<f64>,
    pub(crate) water_drag: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRipples {
    pub(crate) wave_speed: Option<f64>,
    pub(crate) damping: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObject {
    pub(crate) model: String,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) position: Option<[f64; 3]>,
    pub(crate) scale: Option<f64>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) rotation_deg: Option<[f64; 3]>,
    pub(crate) albedo: Option<f64>,
    pub(crate) albedo_below_water: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSeaColour {
    pub(crate) planes: Option<i64>,
    pub(crate) spacing: Option<f64>,
    pub(crate) n_theta: Option<i64>,
    pub(crate) n_phi: Option<i64>,
    pub(crate) sky_theta: Option<i64>,
    pub(crate) sky_phi: Option<i64>,
    pub(crate) table_grid: Option<i64>,
    pub(crate) table_lengths: Option<i64>,
    pub(crate) map_stride: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawImage {
    pub(crate) width: Option<i64>,
    pub(crate) height: Option<i64>,
    pub(crate) exposure: Option<f64>,
    pub(crate) tonemap: Option<String>,
    pub(crate) white: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCamera {
    pub(crate) projection: Option<String>,
    #[serde(deserialize_with = "exact::req")]
    pub(crate) position: [f64; 3],
    #[serde(deserialize_with = "exact::req")]
    pub(crate) look_at: [f64; 3],
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) up: Option<[f64; 3]>,
    pub(crate) fov_deg: Option<f64>,
    pub(crate) height: Option<f64>,
    pub(crate) near: Option<f64>,
    pub(crate) far: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSun {
    pub(crate) zenith_deg: Option<f64>,
    pub(crate) azimuth_deg: Option<f64>,
    pub(crate) irradiance: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSky {
    pub(crate) model: Option<String>,
    pub(crate) turbidity: Option<f64>,
    pub(crate) scale: Option<f64>,
    pub(crate) radiance: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWater {
    #[serde(rename = "type")]
    pub(crate) kind: Option<String>,
    pub(crate) jerlov: Option<String>,
    pub(crate) a: Option<f64>,
    pub(crate) b: Option<f64>,
    pub(crate) phase: Option<String>,
    pub(crate) g: Option<f64>,
    pub(crate) index: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSurface {
    pub(crate) kind: Option<String>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) min: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) max: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) cells: Option<[i64; 2]>,
    pub(crate) time: Option<f64>,
    pub(crate) slope_variance: Option<f64>,
    pub(crate) waves: Option<Vec<RawWave>>,
    pub(crate) fft: Option<RawFft>,
    pub(crate) ripples: Option<RawRipples>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWave {
    pub(crate) amplitude: f64,
    pub(crate) wavelength: f64,
    pub(crate) direction_deg: Option<f64>,
    pub(crate) phase_deg: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFft {
    pub(crate) tile_size: Option<f64>,
    pub(crate) resolution: Option<i64>,
    pub(crate) wind_speed: Option<f64>,
    pub(crate) wind_direction_deg: Option<f64>,
    pub(crate) amplitude: Option<f64>,
    pub(crate) small_wave_cutoff: Option<f64>,
    pub(crate) seed: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBottom {
    pub(crate) kind: Option<String>,
    pub(crate) depth: Option<f64>,
    pub(crate) albedo: Option<f64>,
    /// Piecewise-linear albedo: [[wavelength_nm, albedo], …]
    #[serde(default, deserialize_with = "exact::opt_vec")]
    pub(crate) albedo_spectrum: Option<Vec<[f64; 2]>>,
    /// "none" or "ripples" (sand ripple marks modulating the albedo by ±15%).
    pub(crate) pattern: Option<String>,
    /// kind = "slope": depth increases along direction_deg at slope_deg, clamped.
    pub(crate) slope_deg: Option<f64>,
    pub(crate) direction_deg: Option<f64>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) origin: Option<[f64; 2]>,
    pub(crate) min_depth: Option<f64>,
    pub(crate) max_depth: Option<f64>,
    /// kind = "heightmap": a grey-scale PNG, its extent, and the depths of black and white.
    pub(crate) file: Option<String>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) min: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) max: Option<[f64; 2]>,
    pub(crate) depth_black: Option<f64>,
    pub(crate) depth_white: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpectrum {
    pub(crate) bands: Option<i64>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub(crate) range_nm: Option<[f64; 2]>,
}
