//! The mutations of the fuzz test: the scene format's schema as `src/scene/build*.rs` checks
//! it, presets made cheap to render, and the operators that change them, each saying whether
//! what it wrote must be refused.
use toml::Value;

use super::*;

// ---------------------------------------------------------------------------------------------
// The scene format's schema, as `src/scene/build*.rs` checks it

#[derive(Clone, Copy, Debug)]
pub enum Spec {
    /// A number in [lo, hi] ((lo, hi) when open), checked as the f32 it becomes.
    F { lo: f64, hi: f64, open: bool },
    /// An integer in lo..=hi; `moderate`: the largest value the fuzz writes inside the range
    /// (a resolution whose range end would be slow, not wrong).
    I { lo: i64, hi: i64, moderate: Option<i64> },
    /// One of these strings.
    E(&'static [&'static str]),
    /// A fixed-length array.
    A(usize),
    /// A string.
    S,
    /// A table (or an array of tables).
    T,
}

pub const fn f(lo: f64, hi: f64) -> Spec {
    Spec::F { lo, hi, open: false }
}
pub const fn fo(lo: f64, hi: f64) -> Spec {
    Spec::F { lo, hi, open: true }
}
pub const fn i(lo: i64, hi: i64, moderate: Option<i64>) -> Spec {
    Spec::I { lo, hi, moderate }
}

pub const PIPELINES: &[&str] = &["surface", "sea_colour", "underwater", "surface_caustics"];
pub const PHASES: &[&str] = &[
    "petzold-clear",
    "petzold-coastal",
    "petzold-harbour",
    "hg",
    "isotropic",
    "molecular",
    "fournier-forand",
];
pub const JERLOV: &[&str] = &["IB", "II", "III", "1C", "3C", "5C"];
pub const M: f64 = 1e6;

#[rustfmt::skip]
pub const SCHEMA: &[(&str, Spec)] = &[
    ("pipeline", Spec::E(PIPELINES)), ("name", Spec::S), ("description", Spec::S),
    ("image", Spec::T), ("image.width", i(1, 16384, Some(24))), ("image.height", i(1, 16384, Some(24))),
    ("image.exposure", fo(0.0, 1e9)), ("image.tonemap", Spec::E(&["clamp", "reinhard"])), ("image.white", fo(0.0, 1e9)),
    ("camera", Spec::T), ("camera.projection", Spec::E(&["perspective", "orthographic"])),
    ("camera.position", Spec::A(3)), ("camera.position[]", f(-M, M)),
    ("camera.look_at", Spec::A(3)), ("camera.look_at[]", f(-M, M)),
    ("camera.up", Spec::A(3)), ("camera.up[]", f(-M, M)),
    ("camera.fov_deg", fo(0.0, 180.0)), ("camera.height", fo(0.0, M)), ("camera.near", fo(0.0, M)), ("camera.far", fo(0.0, 1e7)),
    ("sun", Spec::T), ("sun.zenith_deg", f(0.0, 90.0)), ("sun.azimuth_deg", f(-360.0, 360.0)), ("sun.irradiance", f(0.0, M)),
    ("sky", Spec::T), ("sky.model", Spec::E(&["preetham", "none", "uniform"])),
    ("sky.turbidity", f(1.7, 10.0)), ("sky.scale", f(0.0, M)), ("sky.radiance", f(0.0, M)),
    ("water", Spec::T), ("water.type", Spec::E(&["jerlov", "pure", "custom"])), ("water.jerlov", Spec::E(JERLOV)),
    ("water.a", f(0.0, 100.0)), ("water.b", f(0.0, 100.0)), ("water.phase", Spec::E(PHASES)),
    ("water.g", fo(-1.0, 1.0)), ("water.index", f(1.0, 2.0)),
    ("surface", Spec::T), ("surface.kind", Spec::E(&["flat", "waves", "fft", "ripples"])),
    ("surface.min", Spec::A(2)), ("surface.min[]", f(-M, M)), ("surface.max", Spec::A(2)), ("surface.max[]", f(-M, M)),
    ("surface.cells", Spec::A(2)), ("surface.cells[]", i(1, 4096, Some(64))),
    ("surface.time", f(-M, M)), ("surface.slope_variance", f(0.0, 1.0)),
    ("surface.waves", Spec::T), ("surface.waves[]", Spec::T),
    ("surface.waves[].amplitude", f(0.0, 100.0)), ("surface.waves[].wavelength", fo(0.0, 1e5)),
    ("surface.waves[].direction_deg", f(-360.0, 360.0)), ("surface.waves[].phase_deg", f(-360.0, 360.0)),
    ("surface.fft", Spec::T), ("surface.fft.tile_size", fo(0.0, 1e5)), ("surface.fft.resolution", i(2, 1024, Some(64))),
    ("surface.fft.wind_speed", fo(0.0, 60.0)), ("surface.fft.wind_direction_deg", f(-360.0, 360.0)),
    ("surface.fft.amplitude", f(0.0, 1e3)), ("surface.fft.small_wave_cutoff", f(0.0, 1e3)),
    ("surface.fft.seed", i(0, i64::MAX, None)),
    ("surface.ripples", Spec::T), ("surface.ripples.wave_speed", fo(0.0, 100.0)), ("surface.ripples.damping", f(0.0, 1e3)),
    ("bottom", Spec::T), ("bottom.kind", Spec::E(&["infinite", "constant", "slope", "heightmap"])),
    ("bottom.depth", fo(0.0, 1e4)), ("bottom.albedo", f(0.0, 1.0)),
    ("bottom.albedo_spectrum", Spec::T), ("bottom.albedo_spectrum[]", Spec::A(2)),
    ("bottom.albedo_spectrum[][0]", f(300.0, 900.0)), ("bottom.albedo_spectrum[][1]", f(0.0, 1.0)),
    ("bottom.pattern", Spec::E(&["none", "ripples"])), ("bottom.slope_deg", f(0.0, 80.0)),
    ("bottom.direction_deg", f(-360.0, 360.0)), ("bottom.origin", Spec::A(2)), ("bottom.origin[]", f(-M, M)),
    ("bottom.min_depth", fo(0.0, 1e4)), ("bottom.max_depth", f(0.0, 1e4)), ("bottom.file", Spec::S),
    ("bottom.min", Spec::A(2)), ("bottom.min[]", f(-M, M)), ("bottom.max", Spec::A(2)), ("bottom.max[]", f(-M, M)),
    ("bottom.depth_black", fo(0.0, 1e4)), ("bottom.depth_white", fo(0.0, 1e4)),
    ("spectrum", Spec::T), ("spectrum.bands", i(1, 16, None)), ("spectrum.range_nm", Spec::A(2)),
    ("spectrum.range_nm[0]", f(380.0, 780.0)), ("spectrum.range_nm[1]", f(381.0, 780.0)),
    ("sea_colour", Spec::T), ("sea_colour.planes", i(1, 256, Some(48))), ("sea_colour.spacing", fo(0.0, 1e3)),
    ("sea_colour.n_theta", i(1, 128, Some(8))), ("sea_colour.n_phi", i(1, 256, Some(16))),
    ("sea_colour.sky_theta", i(1, 32, Some(8))), ("sea_colour.sky_phi", i(1, 64, Some(16))),
    ("sea_colour.table_grid", i(2, 256, Some(48))), ("sea_colour.table_lengths", i(2, 1024, Some(64))),
    ("sea_colour.map_stride", i(1, 64, Some(8))),
    ("underwater", Spec::T), ("underwater.planes", i(1, 256, Some(24))), ("underwater.spacing", fo(0.0, 1e3)),
    ("underwater.shadow_map", i(16, 8192, Some(512))), ("underwater.phase_at", Spec::E(&["fragment", "vertex"])),
    ("surface_caustics", Spec::T), ("surface_caustics.planes", i(1, 128, Some(16))),
    ("surface_caustics.spacing", fo(0.0, 100.0)), ("surface_caustics.slice_size", i(8, 4096, Some(128))),
    ("surface_caustics.floor_size", i(8, 8192, Some(256))), ("surface_caustics.reflection_planes", i(1, 128, Some(16))),
    ("surface_caustics.reflected_planes", i(1, 128, Some(8))), ("surface_caustics.reflected_spacing", fo(0.0, 100.0)),
    ("surface_caustics.shadow_map", i(16, 8192, Some(512))),
    ("animation", Spec::T), ("animation.fps", fo(0.0, 1e4)), ("animation.frames", i(1, 1_000_000, None)),
    ("animation.drop", Spec::T), ("animation.drop.object", i(0, 1_000_000, None)),
    ("animation.drop.height", fo(0.0, 1e3)), ("animation.drop.water_drag", fo(0.0, 1e4)),
    ("objects", Spec::T), ("objects[]", Spec::T), ("objects[].model", Spec::S),
    ("objects[].position", Spec::A(3)), ("objects[].position[]", f(-M, M)), ("objects[].scale", fo(0.0, M)),
    ("objects[].rotation_deg", Spec::A(3)), ("objects[].rotation_deg[]", f(-360.0, 360.0)),
    ("objects[].albedo", f(0.0, 1.0)), ("objects[].albedo_below_water", f(0.0, 1.0)),
];

/// Keys a scene must have (deleting one must be refused).
pub const REQUIRED: &[&str] = &[
    "camera",
    "camera.position",
    "camera.look_at",
    "objects[].model",
    "surface.waves[].amplitude",
    "surface.waves[].wavelength",
];

/// Deleting these would give the 640×480 default image: a size, not a mutation worth its time.
pub const NOT_DELETED: &[&str] = &["image", "image.width", "image.height"];

pub fn spec_of(p: &[Seg]) -> Option<Spec> {
    let names = schema_names(p);
    names
        .iter()
        .find_map(|n| SCHEMA.iter().find(|(k, _)| k == n).map(|(_, s)| *s))
}

/// Whether a number passes its check as the f32 the scene keeps (the 1e-300 → 0).
pub fn valid_number(x: f64, lo: f64, hi: f64, open: bool) -> bool {
    let inside = |v: f64| if open { v > lo && v < hi } else { v >= lo && v <= hi };
    x.is_finite() && inside(x) && inside(x as f32 as f64) && (x as f32).is_finite()
}

// ---------------------------------------------------------------------------------------------
// The fuzz: cheap presets, mutations

/// A preset made cheap to render at 16×12 pixels: coarser meshes, fewer scattering directions
/// and sky beams, small shadow maps, atlases and tables, and every pipeline's table present
/// (cheap), so that a pipeline swapped in by a mutation is as cheap as the preset's own.
pub fn cheapen(v: &mut Value) {
    let cheap_int = |v: &mut Value, dotted: &str, x: i64| {
        let p = path_of(dotted);
        let cur = get(v, &p).and_then(Value::as_integer);
        if cur.is_none_or(|c| c > x) {
            let table = &p[..p.len() - 1];
            if get(v, table).is_none() {
                set(v, table, Value::Table(Default::default()));
            }
            set(v, &p, Value::Integer(x));
        }
    };
    set(v, &path_of("image.width"), Value::Integer(16));
    set(v, &path_of("image.height"), Value::Integer(12));
    if let Some(Value::Array(c)) = get_mut(v, &path_of("surface.cells")) {
        for x in c.iter_mut() {
            if let Value::Integer(n) = x {
                *n = ((*n / 4) & !1).clamp(8, 48);
            }
        }
    }
    if get(v, &path_of("surface.fft")).is_some() {
        cheap_int(v, "surface.fft.resolution", 32);
    }
    // Plane counts stay as the presets have them (cheap, and the depth they reach matters:
    // fig3b over a floor gives NaN with 24 planes 2 m apart and not with 8).
    for (k, x) in [
        ("sea_colour.planes", 48),
        ("sea_colour.n_theta", 2),
        ("sea_colour.n_phi", 4),
        ("sea_colour.sky_theta", 2),
        ("sea_colour.sky_phi", 4),
        ("sea_colour.table_grid", 8),
        ("sea_colour.table_lengths", 8),
        ("underwater.planes", 16),
        ("underwater.shadow_map", 128),
        ("surface_caustics.planes", 16),
        ("surface_caustics.slice_size", 32),
        ("surface_caustics.floor_size", 64),
        ("surface_caustics.reflection_planes", 4),
        ("surface_caustics.reflected_planes", 2),
        ("surface_caustics.shadow_map", 128),
    ] {
        cheap_int(v, k, x);
    }
}

/// What one mutation did, and what it makes invalid on its face (path, the value it wrote,
/// why it must be refused).
pub struct Mutation {
    pub desc: String,
    pub refuse: Option<(Vec<Seg>, String, String)>,
}

pub fn mutation(desc: String) -> Option<Mutation> {
    Some(Mutation { desc, refuse: None })
}

pub fn refusing(desc: String, v: &Value, p: &[Seg], why: &str) -> Option<Mutation> {
    Some(Mutation {
        refuse: Some((p.to_vec(), snapshot(get(v, p)), why.to_string())),
        desc,
    })
}

pub const EXTREMES: [f64; 14] = [
    0.0,
    -0.0,
    -1.0,
    1e-300,
    -1e-300,
    5e-324,
    1e-45,
    1e30,
    -1e30,
    1e39,
    f64::MAX,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];
pub const INT_EXTREMES: [i64; 7] = [0, -1, 1, i64::MAX, i64::MIN, 1 << 31, 1 << 32];

/// A number near the ends of [lo, hi]: an end, just beyond, just inside, a value that rounds
/// onto an end as f32, the middle.
pub fn push_float(r: &mut Rng, lo: f64, hi: f64) -> f64 {
    let span = (hi - lo).abs().max(1e-30);
    let tiny = |x: f64| (x.abs() * 1e-9).max(1e-12);
    match r.below(10) {
        0 => lo,
        1 => hi,
        2 => lo - tiny(lo),
        3 => hi + tiny(hi),
        4 => lo + 1e-300,
        5 => hi - tiny(hi) * 1e-3,
        6 => lo + span * 1e-7,
        7 => lo + span * 0.5,
        8 => hi - span * 1e-3,
        _ => lo + span * r.unit(),
    }
}

pub fn numeric_paths(v: &Value) -> Vec<Vec<Seg>> {
    nodes(v)
        .into_iter()
        .filter(|p| matches!(get(v, p), Some(Value::Float(_) | Value::Integer(_))))
        .collect()
}

/// Scalar schema keys outside arrays whose table exists: places to add a key.
pub fn addable_keys(v: &Value) -> Vec<Vec<Seg>> {
    SCHEMA
        .iter()
        .filter(|(k, s)| !k.contains('[') && matches!(s, Spec::F { .. } | Spec::I { .. }))
        .map(|(k, _)| path_of(k))
        .filter(|p| p.len() == 1 || get(v, &p[..p.len() - 1]).is_some())
        .collect()
}

pub fn op_push(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let mut candidates: Vec<Vec<Seg>> = numeric_paths(v);
    if r.chance(0.3) {
        candidates = addable_keys(v);
    }
    let p = r.pick(&candidates).clone();
    let was = snapshot(get(v, &p));
    match spec_of(&p)? {
        Spec::F { lo, hi, open } => {
            let x = push_float(r, lo, hi);
            set(v, &p, num(x));
            let d = format!(
                "{} = {x:e} (range {lo}..{hi}{}; was {was})",
                path_str(&p),
                if open { " open" } else { "" }
            );
            if valid_number(x, lo, hi, open) {
                mutation(d)
            } else {
                refusing(d, v, &p, "out of its range as f32")
            }
        }
        Spec::I { lo, hi, moderate } => {
            let top = moderate.unwrap_or(hi);
            let x = match r.below(6) {
                0 => lo,
                1 => lo - 1,
                2 => hi.checked_add(1).unwrap_or(i64::MIN),
                3 => top,
                _ => lo + (r.next() % ((top - lo) as u64).saturating_add(1)) as i64,
            };
            set(v, &p, Value::Integer(x));
            let d = format!("{} = {x} (range {lo}..={hi}; was {was})", path_str(&p));
            let pow2 = path_str(&p) != "surface.fft.resolution" || (x > 0 && (x as u64).is_power_of_two());
            if (lo..=hi).contains(&x) && pow2 {
                mutation(d)
            } else {
                refusing(d, v, &p, "out of its integer range")
            }
        }
        _ => None,
    }
}

pub fn op_extreme(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let candidates = numeric_paths(v);
    let p = r.pick(&candidates).clone();
    let was = snapshot(get(v, &p));
    let spec = spec_of(&p);
    if r.chance(0.3) {
        let x = *r.pick(&INT_EXTREMES);
        set(v, &p, Value::Integer(x));
        let d = format!("{} = {x} (was {was})", path_str(&p));
        return match spec {
            Some(Spec::I { lo, hi, .. }) if !(lo..=hi).contains(&x) => refusing(d, v, &p, "out of its integer range"),
            Some(Spec::F { lo, hi, open }) if !valid_number(x as f64, lo, hi, open) => {
                refusing(d, v, &p, "out of its range")
            }
            _ => mutation(d),
        };
    }
    let x = *r.pick(&EXTREMES);
    set(v, &p, num(x));
    let d = format!("{} = {x:e} (was {was})", path_str(&p));
    match spec {
        Some(Spec::I { .. }) => refusing(d, v, &p, "a float for an integer"),
        Some(Spec::F { lo, hi, open }) if !valid_number(x, lo, hi, open) => {
            refusing(d, v, &p, "out of its range as f32")
        }
        _ => mutation(d),
    }
}

pub fn op_delete(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let candidates: Vec<Vec<Seg>> = nodes(v)
        .into_iter()
        .filter(|p| !NOT_DELETED.contains(&path_str(p).as_str()))
        .collect();
    let p = r.pick(&candidates).clone();
    remove(v, &p);
    let d = format!("delete {}", path_str(&p));
    let [_, all] = schema_names(&p);
    let parent = &p[..p.len() - 1];
    if matches!(p.last(), Some(Seg::Idx(_))) && matches!(spec_of(parent), Some(Spec::A(_))) {
        refusing(d, v, parent, "an array of the wrong length")
    } else if REQUIRED.contains(&all.as_str()) {
        refusing(d, v, &p, "a required key deleted")
    } else {
        mutation(d)
    }
}

pub const ENUM_KEYS: [&str; 11] = [
    "pipeline",
    "bottom.kind",
    "water.type",
    "water.jerlov",
    "water.phase",
    "sky.model",
    "surface.kind",
    "camera.projection",
    "image.tonemap",
    "underwater.phase_at",
    "bottom.pattern",
];
pub const BAD_NAMES: [&str; 7] = ["", "none", "Surface", "sea-colour", "2C", "hg ", "PETZOLD-CLEAR"];

pub fn op_enum(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let k = *r.pick(&ENUM_KEYS);
    let p = path_of(k);
    if p.len() > 1 && get(v, &p[..1]).is_none() {
        return None;
    }
    let Some(Spec::E(allowed)) = spec_of(&p) else {
        return None;
    };
    let was = snapshot(get(v, &p));
    if r.chance(0.8) {
        let x = *r.pick(allowed);
        set(v, &p, text(x));
        mutation(format!("{k} = \"{x}\" (was {was})"))
    } else {
        let x = *r.pick(&BAD_NAMES);
        if allowed.contains(&x) {
            return None;
        }
        set(v, &p, text(x));
        refusing(format!("{k} = \"{x}\" (was {was})"), v, &p, "not one of its values")
    }
}

pub fn camera_above() -> (Value, Value) {
    (arr(&[0.0, -14.0, 6.0]), arr(&[0.0, 6.0, -0.6]))
}

pub fn op_pipeline(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let x = *r.pick(PIPELINES);
    set(v, &path_of("pipeline"), text(x));
    let mut d = format!("pipeline = \"{x}\"");
    if r.chance(0.7) {
        let (pos, look) = if x == "underwater" {
            let z = *r.pick(&[-0.5, -1.5, -3.0]);
            (arr(&[0.0, -3.0, z]), arr(&[0.0, 6.0, z + 2.2]))
        } else {
            camera_above()
        };
        d.push_str(&format!(", camera at {pos}"));
        set(v, &path_of("camera.position"), pos);
        set(v, &path_of("camera.look_at"), look);
    }
    mutation(d)
}

pub fn op_water(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let w = match r.below(4) {
        0 => {
            let jerlov = *r.pick(JERLOV);
            table(vec![("type", text("jerlov")), ("jerlov", text(jerlov))])
        }
        1 => table(vec![("type", text("pure"))]),
        _ => {
            let phase = *r.pick(PHASES);
            let mut t = vec![
                ("type", text("custom")),
                ("a", num(*r.pick(&[0.0, 0.001, 0.05, 0.5, 2.0, 10.0, 50.0, 100.0]))),
                ("b", num(*r.pick(&[0.0, 0.001, 0.02, 0.5, 2.0, 10.0, 50.0, 100.0]))),
                ("phase", text(phase)),
            ];
            if phase == "hg" {
                t.push(("g", num(*r.pick(&[-0.99, 0.0, 0.5, 0.9, 0.999]))));
            }
            if r.chance(0.3) {
                t.push(("index", num(*r.pick(&[1.0, 1.333, 1.5, 2.0]))));
            }
            table(t)
        }
    };
    let d = format!("[water] = {w}");
    set(v, &path_of("water"), w);
    mutation(d)
}

pub fn heightmap_file() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/assets/gallery/fig3c.png").to_string()
}

pub fn op_bottom(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let depths = [0.05, 0.5, 2.0, 5.0, 10.0, 20.0, 100.0, 1e3];
    let surface_look = |r: &mut Rng, t: &mut Vec<(&str, Value)>| {
        if r.chance(0.5) {
            t.push(("albedo", num(*r.pick(&[0.0, 0.3, 1.0]))));
        } else {
            t.push((
                "albedo_spectrum",
                Value::Array(vec![arr(&[400.0, 0.22]), arr(&[700.0, 0.48])]),
            ));
        }
        if r.chance(0.5) {
            let pattern = *r.pick(&["none", "ripples"]);
            t.push(("pattern", text(pattern)));
        }
    };
    let b = match r.below(4) {
        0 => table(vec![("kind", text("infinite"))]),
        1 => {
            let mut t = vec![("kind", text("constant")), ("depth", num(*r.pick(&depths)))];
            surface_look(r, &mut t);
            table(t)
        }
        2 => {
            let min = *r.pick(&[0.01, 0.6, 2.0]);
            let mut t = vec![
                ("kind", text("slope")),
                ("depth", num(*r.pick(&depths))),
                ("origin", arr(&[0.0, -6.0])),
                ("slope_deg", num(*r.pick(&[0.0, 5.0, 12.0, 45.0, 80.0]))),
                ("direction_deg", num(r.range(-360.0, 360.0).round())),
                ("min_depth", num(min)),
                ("max_depth", num(min.max(*r.pick(&[2.5, 25.0, 1e4])))),
            ];
            surface_look(r, &mut t);
            table(t)
        }
        _ => {
            let mut t = vec![
                ("kind", text("heightmap")),
                ("file", text(&heightmap_file())),
                ("min", arr(&[-20.0, -20.0])),
                ("max", arr(&[20.0, 40.0])),
                ("depth_black", num(*r.pick(&[0.5, 8.0, 30.0]))),
                ("depth_white", num(*r.pick(&[0.2, 1.0, 4.0]))),
            ];
            surface_look(r, &mut t);
            table(t)
        }
    };
    let d = format!("[bottom] = {b}");
    set(v, &path_of("bottom"), b);
    mutation(d)
}

pub fn random_waves(r: &mut Rng, n: usize) -> Value {
    Value::Array(
        (0..n)
            .map(|_| {
                table(vec![
                    ("amplitude", num(*r.pick(&[0.0, 0.01, 0.06, 0.5, 2.0]))),
                    ("wavelength", num(*r.pick(&[0.05, 0.5, 1.7, 3.1, 50.0, 1e4]))),
                    ("direction_deg", num(r.range(-360.0, 360.0).round())),
                    ("phase_deg", num(r.range(-360.0, 360.0).round())),
                ])
            })
            .collect(),
    )
}

pub fn op_surface_kind(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let Some(Value::Table(s)) = get_mut(v, &path_of("surface")) else {
        return None;
    };
    for k in ["waves", "fft", "ripples"] {
        s.remove(k);
    }
    let kind = *r.pick(&["flat", "waves", "fft", "ripples"]);
    s.insert("kind".into(), text(kind));
    match kind {
        "waves" => {
            let n = 1 + r.below(4);
            s.insert("waves".into(), random_waves(r, n));
        }
        "fft" => {
            s.insert(
                "fft".into(),
                table(vec![
                    ("tile_size", num(*r.pick(&[1.0, 64.0, 1000.0]))),
                    ("resolution", Value::Integer(*r.pick(&[2, 8, 32]))),
                    ("wind_speed", num(*r.pick(&[0.5, 6.0, 30.0, 59.0]))),
                    ("wind_direction_deg", num(r.range(-360.0, 360.0).round())),
                    ("amplitude", num(*r.pick(&[0.0, 3e-6, 1e-3, 1.0]))),
                    ("small_wave_cutoff", num(*r.pick(&[0.0, 0.05, 0.6, 10.0]))),
                    ("seed", Value::Integer(r.below(1000) as i64)),
                ]),
            );
        }
        "ripples" => {
            s.insert(
                "ripples".into(),
                table(vec![
                    ("wave_speed", num(*r.pick(&[0.01, 0.35, 5.0, 99.0]))),
                    ("damping", num(*r.pick(&[0.0, 0.35, 100.0]))),
                ]),
            );
        }
        _ => {}
    }
    mutation(format!("surface.kind = \"{kind}\" with a new table"))
}

pub fn op_camera(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let positions: [[f64; 3]; 12] = [
        [0.0, -14.0, 6.0],
        [0.0, -3.0, -4.2],
        [0.0, 0.0, 1e-6],
        [0.0, 0.0, -1e-6],
        [0.0, 0.0, 0.0],
        [0.0, -18.0, 12.0],
        [1e5, 0.0, 10.0],
        [0.0, 0.0, 1e6],
        [0.0, -5.0, -5.99],
        [0.0, 0.0, -50.0],
        [0.0, 0.0, -0.3],
        [3.0, 2.0, 0.5],
    ];
    let pos = *r.pick(&positions);
    let looks: [[f64; 3]; 6] = [
        [0.0, 8.0, -4.0],
        [0.0, 6.0, -2.0],
        [pos[0], pos[1], pos[2] - 100.0],
        [pos[0] + 1e-9, pos[1], pos[2]],
        [0.0, 0.0, 1e6],
        [0.0, 6.0, pos[2] + 2.0],
    ];
    let look = *r.pick(&looks);
    set(v, &path_of("camera.position"), arr(&pos));
    set(v, &path_of("camera.look_at"), arr(&look));
    let mut d = format!("camera.position = {pos:?}, look_at = {look:?}");
    if r.chance(0.2) {
        if let Some(Value::Table(c)) = get_mut(v, &path_of("camera")) {
            c.remove("fov_deg");
            c.insert("projection".into(), text("orthographic"));
            let h = *r.pick(&[0.1, 10.0, 1e5]);
            c.insert("height".into(), num(h));
            d.push_str(&format!(", orthographic height {h}"));
        }
    }
    mutation(d)
}

pub fn op_array_len(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let candidates: Vec<Vec<Seg>> = nodes(v)
        .into_iter()
        .filter(|p| matches!(spec_of(p), Some(Spec::A(_))) && matches!(get(v, p), Some(Value::Array(_))))
        .collect();
    if candidates.is_empty() {
        return None;
    }
    let p = r.pick(&candidates).clone();
    let Some(Spec::A(len)) = spec_of(&p) else {
        return None;
    };
    let extra = [
        num(f64::NAN),
        Value::Integer(1),
        text("x"),
        table(vec![("a", Value::Integer(1))]),
        num(0.0),
    ];
    let how = r.below(3);
    let x = r.pick(&extra).clone();
    let Some(Value::Array(a)) = get_mut(v, &p) else {
        return None;
    };
    let d = match how {
        0 | 1 => {
            a.push(x.clone());
            if how == 1 {
                a.push(x);
            }
            format!(
                "{} gets extra elements: {} (length {len})",
                path_str(&p),
                Value::Array(a.clone())
            )
        }
        _ if a.len() > 1 => {
            a.pop();
            format!("{} loses its last element (length {len})", path_str(&p))
        }
        _ => {
            a.clear();
            format!("{} = []", path_str(&p))
        }
    };
    refusing(d, v, &p, "an array of the wrong length")
}

pub fn op_type(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let candidates: Vec<Vec<Seg>> = nodes(v).into_iter().filter(|p| spec_of(p).is_some()).collect();
    let p = r.pick(&candidates).clone();
    let wrong = match spec_of(&p)? {
        Spec::F { .. } => vec![text("1.0"), Value::Boolean(true), arr(&[1.0]), table(vec![])],
        Spec::I { .. } => vec![num(2.5), text("16"), Value::Boolean(false)],
        Spec::E(_) | Spec::S => vec![Value::Integer(1), Value::Boolean(true), Value::Array(vec![text("a")])],
        Spec::A(_) => vec![num(1.0), text("[0, 0, 1]"), table(vec![("x", num(1.0))])],
        Spec::T => vec![Value::Integer(1), text("table"), Value::Boolean(true)],
    };
    let x = r.pick(&wrong).clone();
    let d = format!("{} = {x} (a wrong type)", path_str(&p));
    set(v, &p, x);
    refusing(d, v, &p, "a value of the wrong type")
}

pub fn op_unknown_key(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let mut tables: Vec<Vec<Seg>> = nodes(v)
        .into_iter()
        .filter(|p| matches!(get(v, p), Some(Value::Table(_))))
        .collect();
    tables.push(Vec::new());
    let t = r.pick(&tables).clone();
    let mut p = t.clone();
    p.push(key("fuzz_unknown"));
    let target = if t.is_empty() { Some(&mut *v) } else { get_mut(v, &t) };
    if let Some(Value::Table(m)) = target {
        m.insert("fuzz_unknown".into(), Value::Integer(1));
    }
    refusing(format!("unknown key {}", path_str(&p)), v, &p, "an unknown key")
}

pub fn op_objects(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let Value::Table(root) = v else { return None };
    match r.below(3) {
        0 => {
            root.remove("objects");
            if let Some(Value::Table(a)) = root.get_mut("animation") {
                a.remove("drop");
            }
            mutation("no objects".into())
        }
        _ => {
            let model = *r.pick(&["teapot", "lion"]);
            let o = table(vec![
                ("model", text(model)),
                (
                    "position",
                    arr(&[
                        r.range(-2.0, 2.0).round(),
                        r.range(-1.0, 6.0).round(),
                        *r.pick(&[-6.0, -0.4, -0.05, 0.5]),
                    ]),
                ),
                ("scale", num(*r.pick(&[1e-3, 0.015, 0.06, 0.45]))),
                ("rotation_deg", arr(&[0.0, 0.0, r.range(-360.0, 360.0).round()])),
                ("albedo", num(*r.pick(&[0.0, 0.6, 1.0]))),
            ]);
            let d = format!("an object: {o}");
            match root.get_mut("objects") {
                Some(Value::Array(a)) => a.push(o),
                _ => {
                    root.insert("objects".into(), Value::Array(vec![o]));
                }
            }
            mutation(d)
        }
    }
}

pub fn op_animation(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    let has_objects = matches!(get(v, &path_of("objects")), Some(Value::Array(a)) if !a.is_empty());
    let mut t = vec![
        ("fps", num(*r.pick(&[1e-3, 1.0, 30.0, 240.0]))),
        ("frames", Value::Integer(*r.pick(&[1, 120]))),
    ];
    if has_objects && r.chance(0.5) {
        t.push((
            "drop",
            table(vec![
                ("object", Value::Integer(0)),
                ("height", num(*r.pick(&[0.01, 0.7, 10.0]))),
                ("water_drag", num(*r.pick(&[0.1, 6.0, 1e3]))),
            ]),
        ));
    }
    let a = table(t);
    let d = format!("[animation] = {a}");
    set(v, &path_of("animation"), a);
    mutation(d)
}

pub fn op_many_waves(r: &mut Rng, v: &mut Value) -> Option<Mutation> {
    if get(v, &path_of("surface.kind")).and_then(Value::as_str) != Some("waves") {
        return None;
    }
    let n = 5 + r.below(36);
    let w = random_waves(r, n);
    set(v, &path_of("surface.waves"), w);
    mutation(format!("{n} random waves"))
}

pub type Op = fn(&mut Rng, &mut Value) -> Option<Mutation>;

pub const OPS: [(Op, u32); 15] = [
    (op_push, 20),
    (op_extreme, 12),
    (op_delete, 12),
    (op_enum, 10),
    (op_pipeline, 8),
    (op_camera, 8),
    (op_water, 6),
    (op_bottom, 6),
    (op_surface_kind, 5),
    (op_array_len, 5),
    (op_type, 4),
    (op_objects, 4),
    (op_unknown_key, 3),
    (op_animation, 3),
    (op_many_waves, 2),
];

/// Whether a value that must be refused is still in use at the end: `water.g` counts only
/// for custom water with phase "hg", the Preetham sky's keys only for that sky and
/// `sky.radiance` only for the uniform sky (elsewhere the loader does not read them).
pub fn in_use(v: &Value, p: &[Seg]) -> bool {
    let s = |k: &str| get(v, &path_of(k)).and_then(Value::as_str);
    match path_str(p).as_str() {
        "water.g" => s("water.type") == Some("custom") && s("water.phase") == Some("hg"),
        "sky.turbidity" | "sky.scale" => s("sky.model").is_none_or(|m| m == "preetham"),
        "sky.radiance" => s("sky.model") == Some("uniform"),
        _ => true,
    }
}

pub const FUZZ_PRESETS: [&str; 8] = [
    "surface", "fig3a", "fig3b", "fig3c", "fig8a", "fig8b", "fig12a", "fig12b",
];

/// Fuzz case i: a cheap preset and one to three mutations.
pub fn fuzz_case(seed: u64, i: usize) -> Case {
    let mut r = Rng::new(seed ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    let preset = FUZZ_PRESETS[i % FUZZ_PRESETS.len()];
    let mut v = preset_value(preset);
    cheapen(&mut v);
    let n = match r.below(10) {
        0..=4 => 1,
        5..=7 => 2,
        _ => 3,
    };
    // Most cases keep every value valid, to reach the renderers; the rest end with one
    // mutation that must be refused.
    let invalid = r.chance(0.35);
    let total: u32 = OPS.iter().map(|(_, w)| w).sum();
    let mut done: Vec<Mutation> = Vec::new();
    let mut tries = 0;
    while done.len() < n && tries < 200 {
        tries += 1;
        let mut pick = (r.next() % total as u64) as u32;
        let op = OPS
            .iter()
            .find(|(_, w)| {
                if pick < *w {
                    true
                } else {
                    pick -= w;
                    false
                }
            })
            .unwrap()
            .0;
        let before = v.clone();
        let last = done.len() + 1 == n;
        match op(&mut r, &mut v) {
            Some(m) if toml::to_string(&v).is_ok() && m.refuse.is_some() == (invalid && last) => done.push(m),
            _ => v = before,
        }
    }
    let why: Vec<String> = done
        .iter()
        .filter_map(|m| m.refuse.as_ref())
        .filter(|(p, snap, _)| {
            let still = *snap == snapshot(get(&v, p)) && (snap != "<absent>" || get(&v, &p[..p.len() - 1]).is_some());
            still && in_use(&v, p)
        })
        .map(|(p, _, why)| format!("{}: {why}", path_str(p)))
        .collect();
    let expect = if why.is_empty() {
        Expect::Either
    } else {
        Expect::Refused {
            keys: Vec::new(),
            estimate: false,
            forbid: Vec::new(),
            why,
        }
    };
    let desc: Vec<&str> = done.iter().map(|m| m.desc.as_str()).collect();
    Case {
        label: format!("{preset}: {}", desc.join("; ")),
        toml: toml::to_string(&v).unwrap(),
        run: Run::Gpu,
        expect,
    }
}

pub fn fuzz_cases(seed: u64, n: usize) -> Vec<Case> {
    (0..n).map(|i| fuzz_case(seed, i)).collect()
}
