//! Ripples: a damped height-field wave equation excited by a body dropped into the
//! water — the animation of the thesis's figure 12(a), "caustics on a teapot dropped
//! into water".
//!
//! # The equation
//!
//! The surface height h(x, y, t) (metres above the mean plane z = 0) obeys the damped
//! linear wave equation
//!
//! ```text
//! h_tt = c² ∇²h − γ h_t                                              (R1)
//! ```
//!
//! with wave speed c ([`RippleParams::wave_speed`], m/s) and damping γ
//! ([`RippleParams::damping`], 1/s): the height-field water of Gomez, "Interactive
//! Simulation of Water Surfaces" (Game Programming Gems, 2000) and Tessendorf,
//! "Simple Dynamic Water" (SIGGRAPH course notes, 2004).
//!
//! # The scheme
//!
//! Samples h_ij sit on the (cells + 1)² grid of [`RippleParams`], spacing Δx, Δy. The
//! standard explicit leapfrog (second-order central differences in time and space,
//! e.g. Strikwerda, "Finite Difference Schemes and Partial Differential Equations",
//! 2nd ed., §8.1), with the damping term centred, (h^{n+1} − h^{n−1}) / 2Δt:
//!
//! ```text
//! (1 + γΔt/2) h^{n+1} = 2 hⁿ − (1 − γΔt/2) h^{n−1} + c² Δt² L hⁿ         (R2)
//! L h_ij = (h_{i+1,j} − 2h_ij + h_{i−1,j}) / Δx² + (h_{i,j+1} − 2h_ij + h_{i,j−1}) / Δy²
//! ```
//!
//! It is stable for c Δt √(1/Δx² + 1/Δy²) ≤ 1 (the CFL condition; for Δx = Δy,
//! c Δt √2 / Δx ≤ 1). [`RippleSim::step`] accepts any Δt and splits it into equal
//! substeps with a Courant number of at most [`COURANT`] = 0.5.
//!
//! # The boundary: reflecting walls
//!
//! The grid is a tank with vertical walls: Neumann ∂h/∂n = 0, by mirror ghost samples
//! (h_{−1,j} = h_{1,j}, h_{N+1,j} = h_{N−1,j}, the same in y). With trapezoid weights
//! w_ij (½ on an edge, ¼ at a corner) the discrete Laplacian then sums to zero,
//! Σ w L h = 0, so (R2) conserves the volume V = Σ w_ij h_ij Δx Δy exactly (up to
//! rounding; V is also the exact integral of the bilinear interpolant of the samples),
//! and for γ = 0 conserves the discrete energy of [`RippleSim::energy`] exactly. Waves
//! reflect from the walls; make the tank large or γ large enough that reflections are
//! weak within the animation.
//!
//! # The body
//!
//! [`DropParams`] drops a body (a teapot) vertically into the water: free fall, then a
//! C¹ damped sinking to its rest depth. The body is a vertical cylinder for its
//! displacement: as it sinks, the water it displaces, dV = d(submerged volume), is
//! added each substep by [`RippleSim::add_volume`] on a smooth ring just outside its
//! waterline. The body is not a boundary of the simulation: waves pass through its
//! footprint (a simplification: the renderer draws the body over it).
//!
//! [`RippleAnimation`] ties both together frame by frame, bit-identically whatever
//! order the frames are asked for in, so an animation can be split across machines.

use super::{check_param, SurfaceError, GRAVITY};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// Most substeps one [`RippleSim::step`] call may take (a guard against a Δt that
/// would never finish).
const MAX_SUBSTEPS: f64 = 1.0e9;

/// Coordinate of sample `i` of `n` cells between `lo` and `hi` (exactly `hi` at `i = n`),
/// as [`super::SurfaceMesh::build`] places its vertices.
fn coord(lo: f32, hi: f32, i: usize, n: usize) -> f32 {
    if i == n {
        hi
    } else {
        lo + (hi - lo) * (i as f32 / n as f32)
    }
}

/// Trapezoid weight of sample `i` of `n` (½ on the walls, 1 inside).
fn trapezoid(i: usize, n: usize) -> f64 {
    if i == 0 || i == n - 1 {
        0.5
    } else {
        1.0
    }
}

/// Mirror (Neumann) neighbours of sample `i` of `n ≥ 2`: (i − 1, i + 1) with the ghost
/// sample −1 ↦ 1 and n ↦ n − 2.
fn neighbours(i: usize, n: usize) -> (usize, usize) {
    let lo = if i == 0 { 1 } else { i - 1 };
    let hi = if i == n - 1 { n - 2 } else { i + 1 };
    (lo, hi)
}

/// Height increments of a unit volume spread over a ring: (sample index, Δh per m³).
#[derive(Clone, Debug, PartialEq)]
struct RingKernel {
    entries: Vec<(usize, f32)>,
}

/// The ripple state: heights at two time levels on the (cells + 1)² grid.
#[derive(Clone, Debug)]
pub struct RippleSim {
    params: RippleParams,
    nx: usize,
    ny: usize,
    /// hⁿ, index j·nx + i.
    h: Vec<f32>,
    /// h^{n−1}, one substep `dt` earlier.
    h_prev: Vec<f32>,
    /// The last substep, seconds (velocity (hⁿ − h^{n−1}) / dt).
    dt: f32,
    time: f64,
}

impl RippleSim {
    /// Still water (h = 0, at rest) at t = 0.
    pub fn new(params: &RippleParams) -> Result<RippleSim, SurfaceError> {
        params.validate()?;
        let (nx, ny) = (params.cells[0] + 1, params.cells[1] + 1);
        Ok(RippleSim {
            params: params.clone(),
            nx,
            ny,
            h: vec![0.0; nx * ny],
            h_prev: vec![0.0; nx * ny],
            dt: params.max_substep() as f32,
            time: 0.0,
        })
    }

    /// The parameters this simulation was built with.
    pub fn params(&self) -> &RippleParams {
        &self.params
    }

    /// Simulated time, seconds since [`RippleSim::new`].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Current heights hⁿ, metres, index `j·(cells[0] + 1) + i`.
    pub fn heights(&self) -> &[f32] {
        &self.h
    }

    /// Number of equal substeps and their length for a step of `dt` seconds
    /// (each within the Courant limit [`COURANT`]).
    pub fn substeps(&self, dt: f64) -> Result<(u64, f64), SurfaceError> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(SurfaceError::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "must be finite and not negative",
            });
        }
        let m = (dt / self.params.max_substep()).ceil();
        if m > MAX_SUBSTEPS {
            return Err(SurfaceError::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "needs more than 1e9 stable substeps",
            });
        }
        let m = m.max(1.0) as u64;
        Ok((m, dt / m as f64))
    }

    /// Advance by `dt` seconds (any dt ≥ 0): `substeps(dt)` equal steps of (R2).
    pub fn step(&mut self, dt: f32) -> Result<(), SurfaceError> {
        check_param("dt", dt, false)?;
        if dt == 0.0 {
            return Ok(());
        }
        let (m, sub) = self.substeps(dt as f64)?;
        let start = self.time;
        for _ in 0..m {
            self.leapfrog(sub as f32);
        }
        self.time = start + dt as f64;
        Ok(())
    }

    /// One step of (R2) with the mirror boundary, Δt = `dt` (within the CFL limit).
    fn leapfrog(&mut self, dt: f32) {
        if dt != self.dt {
            // Keep the velocity (hⁿ − h^{n−1}) / Δt when Δt changes.
            let r = dt / self.dt;
            for (p, &h) in self.h_prev.iter_mut().zip(&self.h) {
                *p = h - (h - *p) * r;
            }
            self.dt = dt;
        }
        let (nx, ny) = (self.nx, self.ny);
        let d = self.params.spacing();
        let c = self.params.wave_speed;
        let cx = (c * dt / d.x).powi(2);
        let cy = (c * dt / d.y).powi(2);
        let a = 0.5 * self.params.damping * dt;
        // (R2) rewritten as h^{n+1} = hⁿ + [(1 − γΔt/2)(hⁿ − h^{n−1}) + c²Δt² L hⁿ] / (1 + γΔt/2):
        // a level, still surface then stays exactly level in f32, so rounding cannot feed a
        // slowly damped drift of the mean (which in the form (R2) it does, at a rate 1/γΔt).
        let p = 1.0 / (1.0 + a);
        let qp = (1.0 - a) * p;
        let h = &self.h;
        for j in 0..ny {
            let (jm, jp) = neighbours(j, ny);
            let row = &h[j * nx..(j + 1) * nx];
            let down = &h[jm * nx..(jm + 1) * nx];
            let up = &h[jp * nx..(jp + 1) * nx];
            let prev = &mut self.h_prev[j * nx..(j + 1) * nx];
            // Eq. (R2) at one sample: c²Δt² L hⁿ from its four neighbours, then h^{n+1}.
            let update = |hc: f32, left: f32, right: f32, down: f32, up: f32, hp: f32| {
                let lap = cx * (left + right - 2.0 * hc) + cy * (down + up - 2.0 * hc);
                hc + (qp * (hc - hp) + p * lap)
            };
            // The walls use the mirror neighbour; the interior loop is branch-free.
            prev[0] = update(row[0], row[1], row[1], down[0], up[0], prev[0]);
            let last = nx - 1;
            for i in 1..last {
                prev[i] = update(row[i], row[i - 1], row[i + 1], down[i], up[i], prev[i]);
            }
            prev[last] = update(
                row[last],
                row[last - 1],
                row[last - 1],
                down[last],
                up[last],
                prev[last],
            );
        }
        std::mem::swap(&mut self.h, &mut self.h_prev);
        self.time += dt as f64;
    }

    /// The smooth ring of [`RippleSim::add_volume`], normalised to unit volume.
    fn ring_kernel(&self, center: Vec2, radius: f32) -> Result<RingKernel, SurfaceError> {
        check_param("center.x", center.x, false)?;
        check_param("center.y", center.y, false)?;
        check_param("radius", radius, false)?;
        if radius < 0.0 {
            return Err(SurfaceError::InvalidParameter {
                name: "radius",
                value: radius as f64,
                reason: "must not be negative",
            });
        }
        let p = &self.params;
        let d = p.spacing();
        let width = ring_width(radius, d);
        let mid = radius + 0.5 * width;
        let reach = radius + width;
        // Sample index range covering the ring's bounding box, clamped to the grid.
        let range = |c: f32, lo: f32, step: f32, n: usize| {
            let a = ((c - reach - lo) / step).floor().max(0.0) as usize;
            let b = ((c + reach - lo) / step).ceil().max(0.0) as usize;
            (a.min(n), b.min(n))
        };
        let (i0, i1) = range(center.x, p.min.x, d.x, p.cells[0]);
        let (j0, j1) = range(center.y, p.min.y, d.y, p.cells[1]);
        let mut raw = Vec::new();
        let mut total = 0.0f64;
        for j in j0..=j1 {
            let y = coord(p.min.y, p.max.y, j, p.cells[1]);
            for i in i0..=i1 {
                let x = coord(p.min.x, p.max.x, i, p.cells[0]);
                let s = ((Vec2::new(x, y) - center).length() - mid) / width;
                if s.abs() < 0.5 {
                    let k = (PI * s).cos().powi(2) as f64;
                    total += k * trapezoid(i, self.nx) * trapezoid(j, self.ny);
                    raw.push((j * self.nx + i, k));
                }
            }
        }
        if total <= 0.0 {
            return Err(SurfaceError::InvalidParameter {
                name: "center",
                value: center.length() as f64,
                reason: "the ring around the body misses every sample of the ripple grid",
            });
        }
        let norm = total * d.x as f64 * d.y as f64;
        let entries = raw.into_iter().map(|(idx, k)| (idx, (k / norm) as f32)).collect();
        Ok(RingKernel { entries })
    }

    fn apply_kernel(&mut self, kernel: &RingKernel, volume: f32) {
        for &(idx, g) in &kernel.entries {
            // Raise both time levels: a displacement, not a velocity impulse, so the
            // volume (and the mean level) does not drift afterwards.
            let dh = volume * g;
            self.h[idx] += dh;
            self.h_prev[idx] += dh;
        }
    }

    /// Add `volume` m³ of water (negative removes it), displaced by a body at `center`
    /// whose waterline has radius `radius` (m): the volume is spread over a ring just
    /// outside the body, radii `radius` to `radius + w` with w = max(radius / 2, 4 Δ)
    /// (Δ = the larger grid spacing), profile cos²(π (r − radius − w/2) / w), normalised
    /// over the samples it covers so that [`RippleSim::total_volume`] grows by exactly
    /// `volume` (up to rounding). `radius` = 0 gives a small bump for a point source.
    /// Fails if the ring misses the grid.
    pub fn add_volume(&mut self, center: Vec2, radius: f32, volume: f32) -> Result<(), SurfaceError> {
        check_param("volume", volume, false)?;
        let kernel = self.ring_kernel(center, radius)?;
        self.apply_kernel(&kernel, volume);
        Ok(())
    }

    /// Volume above the mean plane, V = Σ w_ij h_ij Δx Δy (trapezoid weights), m³.
    pub fn total_volume(&self) -> f64 {
        let d = self.params.spacing().as_dvec2();
        let mut v = 0.0;
        for j in 0..self.ny {
            let wy = trapezoid(j, self.ny);
            for i in 0..self.nx {
                v += wy * trapezoid(i, self.nx) * self.h[j * self.nx + i] as f64;
            }
        }
        v * d.x * d.y
    }

    /// The discrete energy per unit density (m⁵/s²) between hⁿ⁻¹ and hⁿ,
    /// E = ½ Σ w ((hⁿ − hⁿ⁻¹)/Δt)² ΔA + ½ c² ⟨D hⁿ, D hⁿ⁻¹⟩ ΔA,
    /// where ⟨D f, D g⟩ sums the products of the forward differences of f and g over the
    /// grid edges (divided by Δx² or Δy², edges on a wall weighted ½). (R2) with γ = 0 and
    /// the mirror walls conserves E exactly; with γ > 0 E decays at the rate
    /// γ Σ w ((h^{n+1} − h^{n−1}) / 2Δt)² ΔA, ≈ e^{−γt} on average.
    pub fn energy(&self) -> f64 {
        let (nx, ny) = (self.nx, self.ny);
        let d = self.params.spacing().as_dvec2();
        let dt = self.dt as f64;
        let (h, hp) = (&self.h, &self.h_prev);
        let at = |v: &[f32], i: usize, j: usize| v[j * nx + i] as f64;
        let (mut kinetic, mut ex, mut ey) = (0.0, 0.0, 0.0);
        for j in 0..ny {
            let wy = trapezoid(j, ny);
            for i in 0..nx {
                let wx = trapezoid(i, nx);
                let v = (at(h, i, j) - at(hp, i, j)) / dt;
                kinetic += wx * wy * v * v;
                if i + 1 < nx {
                    ex += wy * (at(h, i + 1, j) - at(h, i, j)) * (at(hp, i + 1, j) - at(hp, i, j));
                }
                if j + 1 < ny {
                    ey += wx * (at(h, i, j + 1) - at(h, i, j)) * (at(hp, i, j + 1) - at(hp, i, j));
                }
            }
        }
        let c2 = (self.params.wave_speed as f64).powi(2);
        let potential = c2 * (ex / (d.x * d.x) + ey / (d.y * d.y));
        0.5 * (kinetic + potential) * d.x * d.y
    }

    /// A copy of the current heights as a frame for rendering.
    pub fn frame(&self) -> RippleFrame {
        RippleFrame {
            nx: self.nx,
            ny: self.ny,
            min: self.params.min,
            max: self.params.max,
            heights: self.h.clone(),
        }
    }
}

/// Ring width w = max(radius / 2, 4 Δ) of [`RippleSim::add_volume`].
fn ring_width(radius: f32, spacing: Vec2) -> f32 {
    (0.5 * radius).max(4.0 * spacing.max_element())
}

mod drop;
mod frame;
mod params;
#[cfg(test)]
mod tests;

pub use drop::{DropParams, RippleAnimation};
pub use frame::RippleFrame;
pub use params::{RippleParams, COURANT, MAX_CELLS};
