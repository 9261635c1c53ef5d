//! Helpers shared by the §4 integration tests (`underwater.rs`, `underwater_presets.rs`).
#![allow(dead_code)]
use waterlight::gl::{BackendChoice, Context};
use waterlight::underwater::Parts;

pub const CAUSTICS: Parts = Parts {
    ambient: false,
    caustics: true,
    shafts: false,
};

pub const SHAFTS: Parts = Parts {
    ambient: false,
    caustics: false,
    shafts: true,
};

pub fn ctx() -> Context {
    Context::new(BackendChoice::Egl).expect("headless GL (EGL)")
}

pub fn rel_rmse(a: &[f32], b: &[f32]) -> f32 {
    let num: f32 = a.iter().zip(b).map(|(g, r)| (g - r).powi(2)).sum();
    let den: f32 = b.iter().map(|r| r * r).sum();
    (num / den).sqrt()
}
