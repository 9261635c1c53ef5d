//! The dropped body ([`DropParams`]) and the frame-by-frame animation ([`RippleAnimation`]).

use super::*;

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
