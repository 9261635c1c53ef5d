//! Tests of the ripple simulation: stability, volume, energy, ring speed, determinism.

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

/// The cost model of scene validation: the samples times the substeps a frame is stepped in.
#[test]
fn frame_updates_are_the_samples_times_the_substeps_of_a_frame() {
    // Δx = 2/64 m at c = 1 m/s: substeps of at most 0.5 Δx / (c √2) = 11.05 ms, so a frame of
    // 1/30 s takes 4 and one of 1 ms takes 1 (at least one a frame).
    let p = tank(64, 1.0, 0.5);
    assert_eq!(p.frame_updates(30.0), 4.0 * 65.0 * 65.0);
    assert_eq!(p.frame_updates(1000.0), 65.0 * 65.0);
    for (cells, c, fps) in [(16, 0.3, 24.0), (128, 0.35, 30.0), (200, 2.0, 7.5), (31, 0.01, 60.0)] {
        let p = tank(cells, c, 0.1);
        let sim = RippleSim::new(&p).unwrap();
        let (m, _) = sim.substeps(1.0 / fps).unwrap();
        let samples = ((cells + 1) * (cells + 1)) as f64;
        assert_eq!(
            p.frame_updates(fps),
            m as f64 * samples,
            "{cells} cells, c = {c}, {fps} fps"
        );
    }
}
