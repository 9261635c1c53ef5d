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

    pub fn req<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(d: D) -> Result<[T; N], D::Error> {
        Exact::deserialize(d).map(|e| e.0)
    }

    pub fn opt<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<[T; N]>, D::Error> {
        Option::<Exact<T, N>>::deserialize(d).map(|o| o.map(|e| e.0))
    }

    pub fn opt_vec<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<Vec<[T; N]>>, D::Error> {
        Option::<Vec<Exact<T, N>>>::deserialize(d).map(|o| o.map(|v| v.into_iter().map(|e| e.0).collect()))
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    pub name: Option<String>,
    pub description: Option<String>,
    pub pipeline: Option<String>,
    pub image: Option<RawImage>,
    pub camera: RawCamera,
    pub sun: Option<RawSun>,
    pub sky: Option<RawSky>,
    pub water: Option<RawWater>,
    pub surface: Option<RawSurface>,
    pub bottom: Option<RawBottom>,
    pub spectrum: Option<RawSpectrum>,
    pub sea_colour: Option<RawSeaColour>,
    pub underwater: Option<RawUnderwater>,
    pub surface_caustics: Option<RawSurfaceCaustics>,
    pub animation: Option<RawAnimation>,
    pub objects: Option<Vec<RawObject>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawUnderwater {
    pub planes: Option<i64>,
    pub spacing: Option<f64>,
    pub shadow_map: Option<i64>,
    pub phase_at: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSurfaceCaustics {
    pub planes: Option<i64>,
    pub spacing: Option<f64>,
    pub slice_size: Option<i64>,
    pub floor_size: Option<i64>,
    pub reflection_planes: Option<i64>,
    pub reflected_planes: Option<i64>,
    pub reflected_spacing: Option<f64>,
    pub shadow_map: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnimation {
    pub fps: Option<f64>,
    pub frames: Option<i64>,
    pub drop: Option<RawDrop>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDrop {
    pub object: Option<i64>,
    pub height: Option<f64>,
    pub water_drag: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRipples {
    pub wave_speed: Option<f64>,
    pub damping: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObject {
    pub model: String,
    #[serde(default, deserialize_with = "exact::opt")]
    pub position: Option<[f64; 3]>,
    pub scale: Option<f64>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub rotation_deg: Option<[f64; 3]>,
    pub albedo: Option<f64>,
    pub albedo_below_water: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSeaColour {
    pub planes: Option<i64>,
    pub spacing: Option<f64>,
    pub n_theta: Option<i64>,
    pub n_phi: Option<i64>,
    pub sky_theta: Option<i64>,
    pub sky_phi: Option<i64>,
    pub table_grid: Option<i64>,
    pub table_lengths: Option<i64>,
    pub map_stride: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawImage {
    pub width: Option<i64>,
    pub height: Option<i64>,
    pub exposure: Option<f64>,
    pub tonemap: Option<String>,
    pub white: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCamera {
    pub projection: Option<String>,
    #[serde(deserialize_with = "exact::req")]
    pub position: [f64; 3],
    #[serde(deserialize_with = "exact::req")]
    pub look_at: [f64; 3],
    #[serde(default, deserialize_with = "exact::opt")]
    pub up: Option<[f64; 3]>,
    pub fov_deg: Option<f64>,
    pub height: Option<f64>,
    pub near: Option<f64>,
    pub far: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSun {
    pub zenith_deg: Option<f64>,
    pub azimuth_deg: Option<f64>,
    pub irradiance: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSky {
    pub model: Option<String>,
    pub turbidity: Option<f64>,
    pub scale: Option<f64>,
    pub radiance: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWater {
    #[serde(rename = "type")]
    pub kind: Option<String>,
    pub jerlov: Option<String>,
    pub a: Option<f64>,
    pub b: Option<f64>,
    pub phase: Option<String>,
    pub g: Option<f64>,
    pub index: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSurface {
    pub kind: Option<String>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub min: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub max: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub cells: Option<[i64; 2]>,
    pub time: Option<f64>,
    pub slope_variance: Option<f64>,
    pub waves: Option<Vec<RawWave>>,
    pub fft: Option<RawFft>,
    pub ripples: Option<RawRipples>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWave {
    pub amplitude: f64,
    pub wavelength: f64,
    pub direction_deg: Option<f64>,
    pub phase_deg: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFft {
    pub tile_size: Option<f64>,
    pub resolution: Option<i64>,
    pub wind_speed: Option<f64>,
    pub wind_direction_deg: Option<f64>,
    pub amplitude: Option<f64>,
    pub small_wave_cutoff: Option<f64>,
    pub seed: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBottom {
    pub kind: Option<String>,
    pub depth: Option<f64>,
    pub albedo: Option<f64>,
    /// Piecewise-linear albedo: [[wavelength_nm, albedo], …]
    #[serde(default, deserialize_with = "exact::opt_vec")]
    pub albedo_spectrum: Option<Vec<[f64; 2]>>,
    /// "none" or "ripples" (sand ripple marks modulating the albedo by ±15%).
    pub pattern: Option<String>,
    /// kind = "slope": depth increases along direction_deg at slope_deg, clamped.
    pub slope_deg: Option<f64>,
    pub direction_deg: Option<f64>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub origin: Option<[f64; 2]>,
    pub min_depth: Option<f64>,
    pub max_depth: Option<f64>,
    /// kind = "heightmap": a grey-scale PNG, its extent, and the depths of black and white.
    pub file: Option<String>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub min: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub max: Option<[f64; 2]>,
    pub depth_black: Option<f64>,
    pub depth_white: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpectrum {
    pub bands: Option<i64>,
    #[serde(default, deserialize_with = "exact::opt")]
    pub range_nm: Option<[f64; 2]>,
}
