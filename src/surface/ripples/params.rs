//! The ripple simulation's grid and physics ([`RippleParams`]), and their limits.
use super::super::{check_param, SurfaceError};
use glam::Vec2;

/// Largest Courant number c Δt √(1/Δx² + 1/Δy²) of a substep of [`super::RippleSim::step`];
/// (R2) is stable up to 1, half of that keeps the numerical dispersion small.
pub const COURANT: f64 = 0.5;

/// Largest number of grid cells along an axis.
pub const MAX_CELLS: usize = 4096;

/// The grid and the physics of the ripple simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct RippleParams {
    /// Corner of the tank with the smallest x and y, metres.
    pub min: Vec2,
    /// Corner of the tank with the largest x and y, metres.
    pub max: Vec2,
    /// Grid cells along x and y; the grid has (cells + 1) samples per axis, the outer
    /// ones on the walls.
    pub cells: [usize; 2],
    /// Wave speed c of (R1), m/s.
    pub wave_speed: f32,
    /// Damping rate γ of (R1), 1/s (0 is undamped).
    pub damping: f32,
}

impl Default for RippleParams {
    /// A 2 m × 2 m tank centred on the origin, 128² cells, c = 0.5 m/s, γ = 0.5 /s.
    fn default() -> Self {
        RippleParams {
            min: Vec2::splat(-1.0),
            max: Vec2::splat(1.0),
            cells: [128, 128],
            wave_speed: 0.5,
            damping: 0.5,
        }
    }
}

impl RippleParams {
    /// Check the extent (finite, non-empty), the cell counts (1 ..= [`MAX_CELLS`]),
    /// the wave speed (finite, > 0) and the damping (finite, ≥ 0).
    pub fn validate(&self) -> Result<(), SurfaceError> {
        let [cx, cy] = self.cells;
        if !(1..=MAX_CELLS).contains(&cx) || !(1..=MAX_CELLS).contains(&cy) {
            return Err(SurfaceError::InvalidMeshSize {
                cells_x: cx,
                cells_y: cy,
                reason: "ripple grid needs 1 to 4096 cells along each axis",
            });
        }
        let (min, max) = (self.min, self.max);
        if !(min.is_finite() && max.is_finite() && min.x < max.x && min.y < max.y) {
            return Err(SurfaceError::InvalidExtent { min, max });
        }
        check_param("wave_speed", self.wave_speed, true)?;
        check_param("damping", self.damping, false)?;
        if self.damping < 0.0 {
            return Err(SurfaceError::InvalidParameter {
                name: "damping",
                value: self.damping as f64,
                reason: "must not be negative",
            });
        }
        Ok(())
    }

    /// Grid spacing (Δx, Δy), metres.
    pub fn spacing(&self) -> Vec2 {
        (self.max - self.min) / Vec2::new(self.cells[0] as f32, self.cells[1] as f32)
    }

    /// Sample updates of one frame at `fps` frames a second, as [`super::RippleAnimation`]
    /// steps it: (cells + 1)² samples times the substeps of 1/fps ([`super::RippleSim::substeps`]).
    pub fn frame_updates(&self, fps: f64) -> f64 {
        let substeps = (1.0 / fps / self.max_substep()).ceil().max(1.0);
        let samples = (self.cells[0] + 1) as f64 * (self.cells[1] + 1) as f64;
        substeps * samples
    }

    /// The largest stable substep: Δt with Courant number [`COURANT`], seconds.
    pub fn max_substep(&self) -> f64 {
        let d = self.spacing().as_dvec2();
        COURANT / (self.wave_speed as f64 * (1.0 / (d.x * d.x) + 1.0 / (d.y * d.y)).sqrt())
    }
}
