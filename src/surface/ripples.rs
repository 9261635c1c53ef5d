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

/// Largest Courant number c Δt √(1/Δx² + 1/Δy²) of a substep of [`RippleSim::step`];
/// (R2) is stable up to 1, half of that keeps the numerical dispersion small.
pub const COURANT: f64 = 0.5;

/// Largest number of grid cells along an axis.
pub const MAX_CELLS: usize = 4096;

/// Most substeps one [`RippleSim::step`] call may take (a guard against a Δt that
/// would never finish).
const MAX_SUBSTEPS: f64 = 1.0e9;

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

    /// The largest stable substep: Δt with Courant number [`COURANT`], seconds.
    pub fn max_substep(&self) -> f64 {
        let d = self.spacing().as_dvec2();
        COURANT / (self.wave_speed as f64 * (1.0 / (d.x * d.x) + 1.0 / (d.y * d.y)).sqrt())
    }
}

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

    /// Current heights hⁿ, metres, index j·(cells[0] + 1) + i.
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

/// One frame of ripple heights on the sample grid, for [`super::HeightField::Ripples`].
#[derive(Clone, Debug, PartialEq)]
pub struct RippleFrame {
    /// Samples along x (cells + 1, ≥ 2).
    pub nx: usize,
    /// Samples along y (cells + 1, ≥ 2).
    pub ny: usize,
    /// Position of sample (0, 0), metres.
    pub min: Vec2,
    /// Position of sample (nx − 1, ny − 1), metres.
    pub max: Vec2,
    /// Heights in metres, index j·nx + i, sample (i, j) at
    /// min + (max − min) · (i / (nx − 1), j / (ny − 1)).
    pub heights: Vec<f32>,
}

impl RippleFrame {
    /// A flat frame (h = 0) of `params`'s grid.
    pub fn flat(params: &RippleParams) -> Result<RippleFrame, SurfaceError> {
        Ok(RippleSim::new(params)?.frame())
    }

    /// Check the sizes (≥ 2 samples per axis, `heights` of nx·ny), the extent and that
    /// every height is finite.
    pub fn validate(&self) -> Result<(), SurfaceError> {
        if self.nx < 2 || self.ny < 2 {
            return Err(SurfaceError::InvalidMeshSize {
                cells_x: self.nx.saturating_sub(1),
                cells_y: self.ny.saturating_sub(1),
                reason: "a ripple frame needs at least 2 samples along each axis",
            });
        }
        let expected = self.nx.saturating_mul(self.ny);
        if self.heights.len() != expected {
            return Err(SurfaceError::GridLength {
                expected,
                got: self.heights.len(),
            });
        }
        let (min, max) = (self.min, self.max);
        if !(min.is_finite() && max.is_finite() && min.x < max.x && min.y < max.y) {
            return Err(SurfaceError::InvalidExtent { min, max });
        }
        match self.heights.iter().find(|h| !h.is_finite()) {
            Some(&h) => Err(SurfaceError::InvalidParameter {
                name: "ripple height",
                value: h as f64,
                reason: "must be finite",
            }),
            None => Ok(()),
        }
    }

    /// Cell of (x, y), clamped to the grid: lower-left sample (i, j), fractions (fx, fy).
    fn cell(&self, x: f32, y: f32) -> (usize, usize, f32, f32) {
        let axis = |v: f32, lo: f32, hi: f32, n: usize| {
            let u = ((v - lo) / (hi - lo) * (n - 1) as f32).clamp(0.0, (n - 1) as f32);
            let i = (u.floor() as usize).min(n - 2);
            (i, u - i as f32)
        };
        let (i, fx) = axis(x, self.min.x, self.max.x, self.nx);
        let (j, fy) = axis(y, self.min.y, self.max.y, self.ny);
        (i, j, fx, fy)
    }

    fn at(&self, i: usize, j: usize) -> f32 {
        self.heights[j * self.nx + i]
    }

    fn bilinear<T>(&self, x: f32, y: f32, f: impl Fn(usize, usize) -> T) -> T
    where
        T: std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<f32, Output = T> + Copy,
    {
        let (i, j, fx, fy) = self.cell(x, y);
        let (a, b, c, d) = (f(i, j), f(i + 1, j), f(i, j + 1), f(i + 1, j + 1));
        let bottom = a + (b - a) * fx;
        let top = c + (d - c) * fx;
        bottom + (top - bottom) * fy
    }

    /// Height at (x, y), metres: bilinear in the samples, clamped to the edge values
    /// outside the grid.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        self.bilinear(x, y, |i, j| self.at(i, j))
    }

    /// Gradient (∂h/∂x, ∂h/∂y) at (x, y): the central differences
    /// ((h_{i+1,j} − h_{i−1,j}) / 2Δx, (h_{i,j+1} − h_{i,j−1}) / 2Δy) at the samples, with
    /// the mirror walls of the simulation (so the normal component is 0 on a wall),
    /// bilinearly interpolated — continuous, and equal to the slope of the bilinear
    /// height as the grid is refined. Zero outside the grid, where the height is
    /// clamped to a constant.
    pub fn gradient(&self, x: f32, y: f32) -> Vec2 {
        let outside = |v: f32, lo: f32, hi: f32| v < lo || v > hi;
        if outside(x, self.min.x, self.max.x) || outside(y, self.min.y, self.max.y) {
            return Vec2::ZERO;
        }
        let d = (self.max - self.min) / Vec2::new((self.nx - 1) as f32, (self.ny - 1) as f32);
        self.bilinear(x, y, |i, j| {
            let (il, ir) = neighbours(i, self.nx);
            let (jd, ju) = neighbours(j, self.ny);
            Vec2::new(
                (self.at(ir, j) - self.at(il, j)) / (2.0 * d.x),
                (self.at(i, ju) - self.at(i, jd)) / (2.0 * d.y),
            )
        })
    }
}

/// A body (the teapot of figure 12(a)) dropped vertically into still water.
///
/// Free fall from `start` at t = 0 until its lowest point touches z = 0 at the entry
/// time t_e = √(2 (start.z + bottom) / g), speed v_e = g t_e. Then, with τ = t − t_e,
/// D = z_e − rest_z (z_e = −bottom, the reference z at entry), α = v_e / D and
/// k = `water_drag`, the body sinks along a sum of two decaying exponentials:
///
/// ```text
/// z(τ) = rest_z + D [A e^{−k₁τ} + (1 − A) e^{−k₂τ}],   A k₁ + (1 − A) k₂ = α
/// k ≤ α:  A = 1, k₁ = α                    (v = v_e e^{−ατ})
/// k > α:  A = α / (k + α), k₁ = k, k₂ = α² / k
/// ```
///
/// z(0) = z_e and z'(0) = −v_e, so the curve is C¹ at entry (the acceleration jumps
/// from −g, as on impact). With positive weights and rates, z decreases monotonically
/// to rest_z, never below it, and the speed decreases monotonically from v_e to 0.
/// A drag at most α cannot stop the body within D, so it slows at the rate α that
/// does, exactly exponentially; a stronger drag brakes it at the rate k (the fraction
/// A of D), after which it sinks slowly (rate α²/k) to rest. Both cases meet at k = α.
#[derive(Clone, Debug, PartialEq)]
pub struct DropParams {
    /// Reference position of the body at t = 0, above the water, metres.
    pub start: Vec3,
    /// Reference z at which the body comes to rest, metres (below −bottom).
    pub rest_z: f32,
    /// z of the body's lowest point relative to its reference position, metres (< 0).
    pub bottom: f32,
    /// z of the body's highest point relative to its reference position, metres.
    pub top: f32,
    /// Mean horizontal radius of the body (its waterline), metres.
    pub radius: f32,
    /// Gravitational acceleration during the fall, m/s².
    pub gravity: f32,
    /// Rate at which the speed relaxes after entry, 1/s (see the type's docs).
    pub water_drag: f32,
}

impl Default for DropParams {
    /// A teapot-sized body (0.2 m tall, radius 0.1 m) dropped from 0.5 m onto the centre,
    /// sinking until its top is 0.1 m under water.
    fn default() -> Self {
        DropParams {
            start: Vec3::new(0.0, 0.0, 0.5),
            rest_z: -0.3,
            bottom: -0.1,
            top: 0.1,
            radius: 0.1,
            gravity: GRAVITY,
            water_drag: 12.0,
        }
    }
}

impl DropParams {
    /// Check finiteness and signs: bottom < 0 < top − bottom, radius, gravity and
    /// water_drag > 0, the body starts at or above the water (start.z + bottom ≥ 0) and
    /// rests with its lowest point under water (rest_z + bottom < 0).
    pub fn validate(&self) -> Result<(), SurfaceError> {
        let bad = |name, value: f32, reason| {
            Err(SurfaceError::InvalidParameter {
                name,
                value: value as f64,
                reason,
            })
        };
        check_param("drop.start.x", self.start.x, false)?;
        check_param("drop.start.y", self.start.y, false)?;
        check_param("drop.start.z", self.start.z, false)?;
        check_param("drop.rest_z", self.rest_z, false)?;
        check_param("drop.top", self.top, false)?;
        check_param("drop.radius", self.radius, true)?;
        check_param("drop.gravity", self.gravity, true)?;
        check_param("drop.water_drag", self.water_drag, true)?;
        check_param("drop.bottom", -self.bottom, true)?;
        if self.top <= self.bottom {
            return bad("drop.top", self.top, "must be above drop.bottom");
        }
        if self.start.z + self.bottom < 0.0 {
            return bad(
                "drop.start.z",
                self.start.z,
                "the body must start above the water (start.z + bottom >= 0)",
            );
        }
        if self.rest_z + self.bottom >= 0.0 {
            return bad(
                "drop.rest_z",
                self.rest_z,
                "the body must rest with its lowest point under water (rest_z + bottom < 0)",
            );
        }
        Ok(())
    }

    /// Time at which the lowest point reaches the water, seconds.
    pub fn entry_time(&self) -> f32 {
        (2.0 * (self.start.z + self.bottom).max(0.0) / self.gravity).sqrt()
    }

    /// Speed at entry v_e = g t_e, m/s (downward).
    pub fn entry_speed(&self) -> f32 {
        self.gravity * self.entry_time()
    }

    /// The sinking curve after entry: (D, A, k₁, k₂) of the type's docs.
    fn sinking(&self) -> (f32, f32, f32, f32) {
        let depth = -self.bottom - self.rest_z;
        let alpha = self.entry_speed() / depth;
        let k = self.water_drag;
        if k <= alpha {
            (depth, 1.0, alpha, alpha)
        } else {
            (depth, alpha / (k + alpha), k, alpha * alpha / k)
        }
    }

    /// Reference position at time t (seconds; t < 0 is the start): free fall, then the
    /// C¹ sinking of the type's docs.
    pub fn position(&self, t: f32) -> Vec3 {
        let t = t.max(0.0);
        let te = self.entry_time();
        let z = if t <= te {
            self.start.z - 0.5 * self.gravity * t * t
        } else {
            let (depth, a, k1, k2) = self.sinking();
            let tau = t - te;
            self.rest_z + depth * (a * (-k1 * tau).exp() + (1.0 - a) * (-k2 * tau).exp())
        };
        Vec3::new(self.start.x, self.start.y, z)
    }

    /// Velocity at time t, m/s: the derivative of [`DropParams::position`] (continuous).
    pub fn velocity(&self, t: f32) -> Vec3 {
        let te = self.entry_time();
        let vz = if t <= 0.0 {
            0.0
        } else if t <= te {
            -self.gravity * t
        } else {
            let (depth, a, k1, k2) = self.sinking();
            let tau = t - te;
            -depth * (a * k1 * (-k1 * tau).exp() + (1.0 - a) * k2 * (-k2 * tau).exp())
        };
        Vec3::new(0.0, 0.0, vz)
    }

    /// Volume of the body under the mean plane z = 0 at time t, m³, the body as a
    /// vertical cylinder of `radius` between `bottom` and `top`:
    /// π r² · clamp(−(z + bottom), 0, top − bottom).
    pub fn submerged_volume(&self, t: f32) -> f32 {
        let z = self.position(t).z;
        let depth = (-(z + self.bottom)).clamp(0.0, self.top - self.bottom);
        PI * self.radius * self.radius * depth
    }
}

/// The ripples of a body dropped into the tank, frame by frame.
///
/// Frame k is the simulation at t = k / fps, reached by stepping every earlier frame
/// interval 1/fps in the same equal substeps, each substep preceded by
/// [`RippleSim::add_volume`] of the change of [`DropParams::submerged_volume`] over
/// that substep, on the ring around the body (its xy and radius do not change). Asking
/// for an earlier frame than the current one restarts from t = 0, so every frame is
/// computed by the same sequence of operations and is bit-identical however the frames
/// are requested (what lets `--shard i/n` split an animation).
#[derive(Clone, Debug)]
pub struct RippleAnimation {
    params: RippleParams,
    drop: Option<DropParams>,
    fps: f32,
    sim: RippleSim,
    /// The frame the simulation is at.
    current: usize,
    /// Substeps per frame and their length, seconds.
    substeps: u64,
    substep: f64,
    kernel: Option<RingKernel>,
}

impl RippleAnimation {
    /// An animation of `params`'s tank at `fps` frames per second, with the body `drop`
    /// (None: still water). Fails on invalid parameters or a body whose ring misses the
    /// grid.
    pub fn new(params: RippleParams, drop: Option<DropParams>, fps: f32) -> Result<RippleAnimation, SurfaceError> {
        check_param("fps", fps, true)?;
        let sim = RippleSim::new(&params)?;
        let kernel = match &drop {
            Some(d) => {
                d.validate()?;
                Some(sim.ring_kernel(d.start.truncate(), d.radius)?)
            }
            None => None,
        };
        let (substeps, substep) = sim.substeps(1.0 / fps as f64)?;
        Ok(RippleAnimation {
            params,
            drop,
            fps,
            sim,
            current: 0,
            substeps,
            substep,
            kernel,
        })
    }

    /// The tank.
    pub fn params(&self) -> &RippleParams {
        &self.params
    }

    /// The dropped body, if any.
    pub fn drop(&self) -> Option<&DropParams> {
        self.drop.as_ref()
    }

    /// Frames per second.
    pub fn fps(&self) -> f32 {
        self.fps
    }

    /// The simulation, at frame [`RippleAnimation::current_frame`].
    pub fn sim(&self) -> &RippleSim {
        &self.sim
    }

    /// The frame the simulation is at.
    pub fn current_frame(&self) -> usize {
        self.current
    }

    /// Time of frame k, seconds: k / fps.
    pub fn time_of(&self, k: usize) -> f64 {
        k as f64 / self.fps as f64
    }

    /// The ripples at frame k (t = k / fps): advances from the current frame, or
    /// restarts from t = 0 if k is earlier.
    pub fn frame(&mut self, k: usize) -> Result<RippleFrame, SurfaceError> {
        if k < self.current {
            self.sim = RippleSim::new(&self.params)?;
            self.current = 0;
        }
        while self.current < k {
            self.advance();
        }
        Ok(self.sim.frame())
    }

    /// Step from frame `current` to `current + 1`.
    fn advance(&mut self) {
        let t0 = self.time_of(self.current);
        let t1 = self.time_of(self.current + 1);
        let m = self.substeps;
        for s in 0..m {
            if let (Some(drop), Some(kernel)) = (&self.drop, &self.kernel) {
                let ta = t0 + s as f64 * self.substep;
                // The last substep ends exactly at t1, where the next frame starts, so
                // the volumes telescope: Σ dV = V(t_k) − V(0).
                let tb = if s + 1 == m {
                    t1
                } else {
                    t0 + (s + 1) as f64 * self.substep
                };
                let dv = drop.submerged_volume(tb as f32) - drop.submerged_volume(ta as f32);
                if dv != 0.0 {
                    self.sim.apply_kernel(kernel, dv);
                }
            }
            self.sim.leapfrog(self.substep as f32);
        }
        self.sim.time = t1;
        self.current += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::HeightField;
    use std::sync::Arc;

    fn tank(cells: usize, c: f32, gamma: f32) -> RippleParams {
        RippleParams {
            min: Vec2::splat(-1.0),
            max: Vec2::splat(1.0),
            cells: [cells, cells],
            wave_speed: c,
            damping: gamma,
        }
    }

    fn max_abs(h: &[f32]) -> f32 {
        h.iter().fold(0.0f32, |m, v| m.max(v.abs()))
    }

    #[test]
    fn validate_rejects_bad_params() {
        assert!(tank(64, 1.0, 0.0).validate().is_ok());
        assert!(tank(0, 1.0, 0.0).validate().is_err());
        assert!(tank(4097, 1.0, 0.0).validate().is_err());
        assert!(tank(64, 0.0, 0.0).validate().is_err());
        assert!(tank(64, f32::NAN, 0.0).validate().is_err());
        assert!(tank(64, 1.0, -1.0).validate().is_err());
        let mut p = tank(64, 1.0, 0.0);
        p.max.x = p.min.x;
        assert!(p.validate().is_err());
        assert!(DropParams::default().validate().is_ok());
        let bad = DropParams {
            rest_z: 0.2,
            ..DropParams::default()
        };
        assert!(bad.validate().is_err());
        let mut sim = RippleSim::new(&tank(16, 1.0, 0.0)).unwrap();
        assert!(sim.step(-1.0).is_err());
        assert!(sim.add_volume(Vec2::new(5.0, 5.0), 0.1, 1e-3).is_err());
    }

    #[test]
    fn add_volume_is_exact_and_volume_is_conserved() {
        let mut sim = RippleSim::new(&tank(96, 1.0, 0.3)).unwrap();
        // Off-centre and overlapping a wall, so the normalisation is exercised.
        sim.add_volume(Vec2::new(0.3, -0.95), 0.1, 2e-3).unwrap();
        let v0 = sim.total_volume();
        assert!((v0 - 2e-3).abs() < 1e-6 * 2e-3, "added {v0}");
        for _ in 0..50 {
            sim.step(0.05).unwrap();
        }
        let v = sim.total_volume();
        assert!(sim.time() > 2.4);
        assert!(((v - v0) / v0).abs() < 1e-4, "volume {v0} -> {v}");
        assert!(max_abs(sim.heights()) > 0.0);
    }

    /// Radius of the sample with the largest h (centre at the origin): the leading crest.
    /// (Not |h|: in 2D a trough of about the same depth trails the crest, and which of
    /// the two is larger changes with time.)
    fn crest_radius(sim: &RippleSim) -> f32 {
        let f = sim.frame();
        let (mut best, mut r) = (0.0f32, 0.0);
        for j in 0..f.ny {
            for i in 0..f.nx {
                let h = f.heights[j * f.nx + i];
                if h > best {
                    best = h;
                    let x = coord(f.min.x, f.max.x, i, f.nx - 1);
                    let y = coord(f.min.y, f.max.y, j, f.ny - 1);
                    r = Vec2::new(x, y).length();
                }
            }
        }
        r
    }

    #[test]
    fn ring_front_travels_at_wave_speed() {
        let c = 0.8;
        let mut sim = RippleSim::new(&tank(400, c, 0.0)).unwrap();
        sim.add_volume(Vec2::ZERO, 0.0, 1e-4).unwrap();
        sim.step(0.3).unwrap();
        let r1 = crest_radius(&sim);
        sim.step(0.5).unwrap();
        let r2 = crest_radius(&sim);
        let speed = (r2 - r1) / 0.5;
        assert!(
            (speed / c - 1.0).abs() < 0.03,
            "crest {r1} -> {r2}: speed {speed}, c = {c}"
        );
        // And the crest itself is where c t puts it (the ring starts at w/2 = 2Δ = 0.01 m).
        let expect = 0.01 + c * 0.8;
        assert!((r2 / expect - 1.0).abs() < 0.03, "crest at {r2}, expected {expect}");
    }

    #[test]
    fn energy_decays_as_exp_minus_gamma_t() {
        let gamma = 1.0;
        let mut sim = RippleSim::new(&tank(200, 1.0, gamma)).unwrap();
        sim.add_volume(Vec2::new(0.1, 0.05), 0.05, 1e-3).unwrap();
        let e0 = sim.energy();
        let t = 1.5;
        sim.step(t).unwrap();
        let rate = -(sim.energy() / e0).ln() / t as f64;
        assert!(
            (rate / gamma as f64 - 1.0).abs() < 0.1,
            "decay rate {rate}, γ = {gamma}"
        );
    }

    #[test]
    fn undamped_energy_is_conserved() {
        let mut sim = RippleSim::new(&tank(100, 1.0, 0.0)).unwrap();
        sim.add_volume(Vec2::new(-0.2, 0.3), 0.05, 1e-3).unwrap();
        let e0 = sim.energy();
        assert!(e0 > 0.0);
        let dt = sim.params().max_substep() as f32;
        let mut worst = 0.0f64;
        for _ in 0..400 {
            sim.step(dt).unwrap();
            worst = worst.max((sim.energy() / e0 - 1.0).abs());
        }
        // The waves reach the walls and reflect within these 400 steps (2.8 s... 0.28 s
        // per 100 steps at Δt ≈ 0.0071 s); exact in theory, rounding only in practice.
        assert!(worst < 0.01, "energy drift {worst}");
    }

    #[test]
    fn large_steps_are_substepped_and_stable() {
        let mut sim = RippleSim::new(&tank(64, 2.0, 0.0)).unwrap();
        sim.add_volume(Vec2::ZERO, 0.1, 1e-3).unwrap();
        let (h0, e0) = (max_abs(sim.heights()), sim.energy());
        let (m, sub) = sim.substeps(1.0).unwrap();
        assert!(m > 50 && sub <= sim.params().max_substep());
        for _ in 0..5 {
            sim.step(1.0).unwrap();
        }
        let h = max_abs(sim.heights());
        assert!(h.is_finite() && h <= 1.5 * h0, "max |h| {h0} -> {h}");
        assert!(sim.energy() <= 1.01 * e0, "energy {e0} -> {}", sim.energy());
        assert!((sim.time() - 5.0).abs() < 1e-9);
    }

    #[test]
    fn centred_disturbance_stays_symmetric() {
        let mut sim = RippleSim::new(&tank(128, 1.0, 0.2)).unwrap();
        sim.add_volume(Vec2::ZERO, 0.1, 1e-3).unwrap();
        sim.step(0.4).unwrap();
        let f = sim.frame();
        let scale = max_abs(&f.heights);
        assert!(scale > 0.0);
        let mut checked = 0;
        for &(x, y) in &[(0.3, 0.1), (0.5, 0.0), (0.2, 0.45), (0.37, 0.29), (0.55, -0.12)] {
            let h = f.height(x, y);
            for (hx, hy) in [(y, x), (-x, y), (x, -y), (-y, -x)] {
                let d = (f.height(hx, hy) - h).abs();
                assert!(d < 1e-3 * scale, "h({x},{y}) = {h} vs h({hx},{hy})");
            }
            if h.abs() > 0.05 * scale {
                checked += 1;
            }
        }
        assert!(checked >= 2, "the probes missed the wave");
    }

    /// A body dropped from 5 cm above the water: it enters at t = 0.10 s (frame 3).
    fn low_drop() -> DropParams {
        DropParams {
            start: Vec3::new(0.1, -0.05, 0.15),
            ..DropParams::default()
        }
    }

    fn drop_anim() -> RippleAnimation {
        let params = RippleParams {
            cells: [64, 64],
            ..RippleParams::default()
        };
        RippleAnimation::new(params, Some(low_drop()), 30.0).unwrap()
    }

    fn same_bits(a: &RippleFrame, b: &RippleFrame) -> bool {
        a == b
            && a.heights
                .iter()
                .zip(&b.heights)
                .all(|(x, y)| x.to_bits() == y.to_bits())
    }

    #[test]
    fn frames_are_identical_in_any_order() {
        let direct = drop_anim().frame(7).unwrap();
        assert!(max_abs(&direct.heights) > 0.0, "the drop made no ripples by frame 7");

        let mut seq = drop_anim();
        for k in 0..7 {
            seq.frame(k).unwrap();
        }
        assert!(same_bits(&seq.frame(7).unwrap(), &direct));
        assert!(same_bits(&seq.frame(7).unwrap(), &direct), "asking twice changed it");

        let mut back = drop_anim();
        let f20 = back.frame(20).unwrap();
        assert!(!same_bits(&f20, &direct));
        assert!(same_bits(&back.frame(7).unwrap(), &direct));
        assert_eq!(back.current_frame(), 7);
    }

    #[test]
    fn animation_volume_matches_submerged_volume() {
        let mut anim = drop_anim();
        let drop = low_drop();
        assert_eq!(anim.frame(2).unwrap(), RippleFrame::flat(anim.params()).unwrap());
        for k in [5usize, 12, 40] {
            anim.frame(k).unwrap();
            let want = drop.submerged_volume(k as f32 / 30.0) as f64;
            let got = anim.sim().total_volume();
            assert!(
                ((got - want) / want).abs() < 1e-4,
                "frame {k}: volume {got}, submerged {want}"
            );
        }
    }

    #[test]
    fn drop_motion_is_continuous_and_settles() {
        // α = v_e / D = 2.80 / 0.4 = 7 /s: a weak drag, the boundary case, strong drags.
        for drag in [0.5f32, 7.0, 12.0, 80.0] {
            let d = DropParams {
                water_drag: drag,
                ..DropParams::default()
            };
            let te = d.entry_time();
            assert!((te - (2.0f32 * 0.4 / 9.81).sqrt()).abs() < 1e-6);
            // The lowest point touches the water at entry.
            assert!((d.position(te).z + d.bottom).abs() < 1e-6);
            assert!(d.position(0.9 * te).z + d.bottom > 0.0);
            assert!(d.position(1.01 * te).z + d.bottom < 0.0);
            // C¹ at entry, and velocity() is the derivative of position().
            let v_in = d.velocity(te + 1e-6).z;
            assert!(
                (v_in + d.entry_speed()).abs() < 1e-3 * d.entry_speed(),
                "drag {drag}: {v_in}"
            );
            for t in [0.5 * te, te + 0.01, te + 0.3] {
                let e = 1e-4;
                let fd = (d.position(t + e).z - d.position(t - e).z) / (2.0 * e);
                let v = d.velocity(t).z;
                assert!(
                    (fd - v).abs() < 0.01 * v.abs() + 1e-3,
                    "drag {drag}, t {t}: {fd} vs {v}"
                );
            }
            // Continuous, monotone, never below rest_z; the speed only drops after entry;
            // the submerged volume only grows.
            let (mut z, mut v) = (d.position(0.0).z, d.submerged_volume(0.0));
            let mut speed = d.entry_speed();
            assert_eq!(z, d.start.z);
            assert_eq!(v, 0.0);
            for n in 1..=20000 {
                let t = n as f32 * 5e-4;
                let (z1, v1) = (d.position(t).z, d.submerged_volume(t));
                assert!(z1 <= z && z - z1 < 2e-3, "drag {drag}, t {t}: z {z} -> {z1}");
                assert!(z1 >= d.rest_z, "drag {drag}, t {t}: below rest");
                assert!(v1 >= v, "drag {drag}, t {t}: volume {v} -> {v1}");
                if t > te {
                    let s = -d.velocity(t).z;
                    assert!(
                        s <= speed * (1.0 + 1e-5) && s >= 0.0,
                        "drag {drag}, t {t}: speed {speed} -> {s}"
                    );
                    speed = s;
                }
                (z, v) = (z1, v1);
            }
            let settled = d.position(60.0).z;
            assert!((settled - d.rest_z).abs() < 1e-5, "drag {drag}: settled at {settled}");
            let full = PI * d.radius * d.radius * (d.top - d.bottom);
            assert!((d.submerged_volume(60.0) - full).abs() < 1e-7);
        }
    }

    #[test]
    fn no_drop_stays_flat() {
        let mut anim = RippleAnimation::new(tank(32, 1.0, 0.1), None, 24.0).unwrap();
        let f = anim.frame(30).unwrap();
        assert!(f.heights.iter().all(|&h| h == 0.0));
        assert_eq!(f, RippleFrame::flat(&tank(32, 1.0, 0.1)).unwrap());
    }

    #[test]
    fn frame_interpolates_clamps_and_has_central_gradient() {
        // h = x + 2y on a 3 × 3 grid over [0, 2]²: bilinear is exact and so are the
        // central differences inside; the mirror walls zero the normal slope on a wall.
        let mut heights = Vec::new();
        for j in 0..3 {
            for i in 0..3 {
                heights.push(i as f32 + 2.0 * j as f32);
            }
        }
        let f = RippleFrame {
            nx: 3,
            ny: 3,
            min: Vec2::ZERO,
            max: Vec2::splat(2.0),
            heights,
        };
        assert!(f.validate().is_ok());
        assert!((f.height(0.5, 1.25) - 3.0).abs() < 1e-6);
        assert_eq!(f.height(-5.0, -5.0), 0.0);
        assert_eq!(f.height(9.0, 1.0), 4.0);
        assert!((f.gradient(1.0, 1.0) - Vec2::new(1.0, 2.0)).length() < 1e-6);
        assert!((f.gradient(0.0, 1.0) - Vec2::new(0.0, 2.0)).length() < 1e-6);
        assert!((f.gradient(0.5, 1.0) - Vec2::new(0.5, 2.0)).length() < 1e-6);
        assert_eq!(f.gradient(2.5, 1.0), Vec2::ZERO);

        let field = HeightField::Ripples(Arc::new(f.clone()));
        assert!(field.validate().is_ok());
        assert_eq!(field.height(0.7, 1.3, 5.0), f.height(0.7, 1.3));
        assert_eq!(field.gradient(0.7, 1.3, 0.0), f.gradient(0.7, 1.3));

        let short = RippleFrame {
            heights: vec![0.0; 8],
            ..f
        };
        assert!(HeightField::Ripples(Arc::new(short)).validate().is_err());
    }
}
