//! Density estimation of the traced flux: irradiance = flux landing near a point per area.
//!
//! - **On objects** ([`PhotonGrid`]): every deposit keeps its point, the geometric normal of the
//!   side the light arrived on and its flux per band, in a hash grid of cells of side r. The
//!   irradiance at x (normal n) is Σ K(d) Φ_p over the deposits within the sphere of radius r
//!   about x whose normal faces the same way (n·n_p > 0.5), with the Epanechnikov kernel
//!   K = 2 (1 − d²/r²) / (π r²) (∫ K dA = 1 over the disc the sphere cuts from a flat patch).
//!   Its smooth edge makes the estimate from stratified rays far less noisy than a hard disc's
//!   (Σ Φ / π r²: the rays crossing the disc's edge come and go), for 4/3 of the variance of
//!   independent rays. Bias: a blur of standard deviation r/√6 per axis (caustic detail finer
//!   than r is smoothed), and an underestimate where the disc leaves the surface (edges, rims,
//!   curvature ≳ 1/r). Noise: about 1/√(0.75 N) for N deposits in the disc, much less where
//!   the light is smooth (stratification).
//! - **On the floor** ([`FloorBins`]): square bins of side h over the part of the floor that
//!   is asked for; each ray's flux is shared bilinearly among the four nearest bin centres
//!   (cloud-in-cell) in fixed point (so the sum is exact and does not depend on the order or
//!   the number of threads), and read back bilinearly between bin centres. Both steps conserve
//!   flux: the reconstruction's integral over the plane is the flux that landed. Bias: a blur
//!   by the cubic B-spline of width 4h (standard deviation 0.58 h per axis); noise: that of
//!   about 4.3 h² / area-per-ray deposits (the B-spline's effective area), again less where
//!   the light is smooth.
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec3};

/// Deposits of flux on objects: point, unit normal (toward the light's side), flux per band.
#[derive(Clone, Debug, Default)]
pub(crate) struct Deposits {
    pub(crate) nb: usize,
    pub(crate) p: Vec<Vec3>,
    pub(crate) n: Vec<Vec3>,
    pub(crate) flux: Vec<f32>,
}

impl Deposits {
    pub(crate) fn new(nb: usize) -> Deposits {
        Deposits {
            nb,
            ..Deposits::default()
        }
    }

    pub(crate) fn push(&mut self, p: Vec3, n: Vec3, flux: &[f32]) {
        self.p.push(p);
        self.n.push(n);
        self.flux.extend_from_slice(flux);
    }

    pub(crate) fn append(&mut self, other: &Deposits) {
        self.p.extend(&other.p);
        self.n.extend(&other.n);
        self.flux.extend(&other.flux);
    }

    pub(crate) fn len(&self) -> usize {
        self.p.len()
    }
}

/// Deposits sorted into a hash grid of cells of side r, for the disc estimate.
pub(crate) struct PhotonGrid {
    r: f32,
    d: Deposits,
    cells: HashMap<[i32; 3], (u32, u32)>,
}

fn cell_of(p: Vec3, r: f32) -> [i32; 3] {
    let c = (p / r).floor();
    [c.x as i32, c.y as i32, c.z as i32]
}

impl PhotonGrid {
    /// Sorts `d` by cell (stably: the order within a cell is the deposit order).
    pub(crate) fn new(d: Deposits, r: f32) -> PhotonGrid {
        let mut order: Vec<u32> = (0..d.len() as u32).collect();
        order.sort_by_key(|&i| cell_of(d.p[i as usize], r));
        let nb = d.nb;
        let mut s = Deposits::new(nb);
        for &i in &order {
            let i = i as usize;
            s.push(d.p[i], d.n[i], &d.flux[i * nb..(i + 1) * nb]);
        }
        let mut cells = HashMap::new();
        let mut start = 0;
        while start < s.len() {
            let key = cell_of(s.p[start], r);
            let mut end = start + 1;
            while end < s.len() && cell_of(s.p[end], r) == key {
                end += 1;
            }
            cells.insert(key, (start as u32, end as u32));
            start = end;
        }
        PhotonGrid { r, d: s, cells }
    }

    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.d.len()
    }

    /// Irradiance per band at `x` on a surface of unit normal `n` (the side that is lit) into
    /// `out`: Σ K Φ_p over the facing deposits within r, K = 2 (1 − d²/r²) / (π r²).
    pub(crate) fn irradiance(&self, x: Vec3, n: Vec3, out: &mut [f32]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        let (r, nb) = (self.r, self.d.nb);
        let c = cell_of(x, r);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(&(a, b)) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for i in a as usize..b as usize {
                        let q2 = (self.d.p[i] - x).length_squared() / (r * r);
                        if q2 >= 1.0 || self.d.n[i].dot(n) <= 0.5 {
                            continue;
                        }
                        let k = 2.0 * (1.0 - q2); // Epanechnikov: ∫ over the disc = π r²
                        for (o, f) in out.iter_mut().zip(&self.d.flux[i * nb..(i + 1) * nb]) {
                            *o += k * f;
                        }
                    }
                }
            }
        }
        let area = std::f32::consts::PI * r * r;
        out.iter_mut().for_each(|v| *v /= area);
    }
}

/// Fixed-point quanta per ray flux: a deposit of flux f adds round(f / Φ_ray · 2³²).
const QUANTA: f64 = 4_294_967_296.0;

/// Flux bins over a rectangle of the floor plane.
pub(crate) struct FloorBins {
    pub(crate) min: Vec2,
    pub(crate) h: f32,
    pub(crate) nx: usize,
    pub(crate) ny: usize,
    nb: usize,
    /// The flux of one ray per band (the fixed-point unit is this over 2³²).
    unit: Vec<f64>,
    bins: Vec<AtomicU64>,
}

impl FloorBins {
    /// Bins of side about `h` covering [lo, hi] (grown by two bins), at most `max_bins` of them
    /// (h grows when the rectangle needs more).
    pub(crate) fn new(lo: Vec2, hi: Vec2, h: f32, ray_flux: &[f32], max_bins: usize) -> FloorBins {
        let (lo, hi) = if lo.cmple(hi).all() {
            (lo, hi)
        } else {
            (Vec2::ZERO, Vec2::ZERO)
        };
        let mut h = h;
        let size = |h: f32| ((hi - lo) / h).ceil() + Vec2::splat(4.0);
        while size(h).x * size(h).y > max_bins as f32 {
            h *= 1.25;
        }
        let s = size(h);
        let (nx, ny) = (s.x as usize, s.y as usize);
        let nb = ray_flux.len();
        FloorBins {
            min: lo - Vec2::splat(2.0 * h),
            h,
            nx,
            ny,
            nb,
            unit: ray_flux.iter().map(|&f| f as f64 / QUANTA).collect(),
            bins: (0..nx * ny * nb).map(|_| AtomicU64::new(0)).collect(),
        }
    }

    /// Adds the flux `flux` (per band) landing at `q`, shared bilinearly among the four bins
    /// whose centres surround it (cloud-in-cell); the share of bins outside is dropped.
    pub(crate) fn add(&self, q: Vec2, flux: &[f32]) {
        let f = (q - self.min) / self.h - Vec2::splat(0.5);
        let (i, j) = (f.x.floor(), f.y.floor());
        let (u, v) = ((f.x - i) as f64, (f.y - j) as f64);
        let (i, j) = (i as i64, j as i64);
        for (di, dj, w) in [
            (0, 0, (1.0 - u) * (1.0 - v)),
            (1, 0, u * (1.0 - v)),
            (0, 1, (1.0 - u) * v),
            (1, 1, u * v),
        ] {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= self.nx as i64 || b >= self.ny as i64 {
                continue;
            }
            let k = (b as usize * self.nx + a as usize) * self.nb;
            for (band, &fl) in flux.iter().enumerate() {
                if self.unit[band] > 0.0 && fl > 0.0 {
                    let q = (w * fl as f64 / self.unit[band]).round() as u64;
                    self.bins[k + band].fetch_add(q, Ordering::Relaxed);
                }
            }
        }
    }

    fn flux(&self, i: i64, j: i64, b: usize) -> f64 {
        if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
            return 0.0;
        }
        let k = (j as usize * self.nx + i as usize) * self.nb + b;
        self.bins[k].load(Ordering::Relaxed) as f64 * self.unit[b]
    }

    /// Total flux in the bins, per band.
    #[cfg(test)]
    pub(crate) fn total(&self) -> Vec<f64> {
        (0..self.nb)
            .map(|b| {
                (0..self.nx as i64 * self.ny as i64)
                    .map(|k| self.flux(k % self.nx as i64, k / self.nx as i64, b))
                    .sum()
            })
            .collect()
    }

    /// Irradiance per band at floor point `q` into `out`: bilinear between bin centres of the
    /// flux per bin area.
    pub(crate) fn irradiance(&self, q: Vec2, out: &mut [f32]) {
        let f = (q - self.min) / self.h - Vec2::splat(0.5);
        let (i, j) = (f.x.floor() as i64, f.y.floor() as i64);
        let (u, v) = ((f.x - i as f32) as f64, (f.y - j as f32) as f64);
        let area = (self.h as f64) * (self.h as f64);
        for (b, o) in out.iter_mut().enumerate() {
            let e = (1.0 - u) * (1.0 - v) * self.flux(i, j, b)
                + u * (1.0 - v) * self.flux(i + 1, j, b)
                + (1.0 - u) * v * self.flux(i, j + 1, b)
                + u * v * self.flux(i + 1, j + 1, b);
            *o = (e / area) as f32;
        }
    }
}
