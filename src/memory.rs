//! What a scene will need in memory, estimated before anything is allocated, and the refusal
//! of a scene that would not fit the machine (an allocation failure aborts the process).
//!
//! The estimate is a sum of terms, each the product of the scene's values that drive it and a
//! cost per unit: peak resident memory on llvmpipe (whose render targets and buffers are host
//! memory) by scaling one value of a preset at a time, rounded up by about a quarter:
//!
//! | pipeline | term | cost |
//! |---|---|---|
//! | every one | pixels (targets, read-back, image) | 110 / 260 B a pixel |
//! | foundation | surface mesh vertices | 80 B a cell |
//! | §3 | surface mesh (maps on its grid) | 800 B a cell |
//! | §3 | sample planes × map grid | 80 B a texel |
//! | §4 | illumination sub-volumes (cells × planes) | 6 KB |
//! | §5 | surface mesh (its volumes through every slab) | 2 KB a cell |
//! | §5 | caustic atlases (tiles × slice_size²) | 100 B a texel |
//!
//! The README's "Memory" section gives the same table for users.
use crate::scene::{PipelineKind, Scene};

/// One term of an estimate: what it is, the scene keys that drive it, bytes.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Term {
    pub(crate) what: &'static str,
    pub(crate) keys: &'static str,
    pub(crate) bytes: f64,
}

/// The memory a scene's render is expected to take at its peak, by term.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Estimate {
    pub(crate) terms: Vec<Term>,
}

const MIB: f64 = 1024.0 * 1024.0;
const GIB: f64 = 1024.0 * MIB;

impl Estimate {
    /// The estimate for the scene's pipeline (the GPU method; its CPU reference holds the same
    /// surface mesh and volumes, and is held to the same bound).
    pub(crate) fn of(scene: &Scene) -> Estimate {
        let px = (scene.image.width * scene.image.height) as f64;
        let [cx, cy] = scene.surface.cells;
        let cells = (cx * cy) as f64;
        let vertices = ((cx + 1) * (cy + 1)) as f64;
        let term = |what, keys, bytes| Term { what, keys, bytes };
        let terms = match scene.pipeline {
            PipelineKind::Surface => vec![
                term("the GL context and programs", "", 160.0 * MIB),
                term("render targets", "image.width × image.height", 110.0 * px),
                term("the surface mesh", "surface.cells", 80.0 * vertices),
            ],
            PipelineKind::SeaColour => {
                let p = &scene.sea_colour;
                let grid = ((cx / p.map_stride + 1) * (cy / p.map_stride + 1)) as f64;
                vec![
                    term("the GL context and programs", "", 110.0 * MIB),
                    term("render targets", "image.width × image.height", 110.0 * px),
                    term("the surface mesh and its maps", "surface.cells", 800.0 * cells),
                    term(
                        "the sample planes' maps",
                        "sea_colour.planes × surface.cells / sea_colour.map_stride²",
                        80.0 * p.planes as f64 * grid,
                    ),
                ]
            }
            PipelineKind::Underwater => {
                let u = &scene.underwater;
                vec![
                    term("the GL context, programs and shadow map", "", 200.0 * MIB),
                    term("render targets", "image.width × image.height", 260.0 * px),
                    term(
                        "illumination sub-volumes",
                        "surface.cells × underwater.planes",
                        6144.0 * cells * u.planes as f64,
                    ),
                ]
            }
            PipelineKind::SurfaceCaustics => {
                let p = &scene.surface_caustics;
                let tiles = (p.planes + 1 + p.reflection_planes) as f64;
                let slice = (p.slice_size * p.slice_size) as f64;
                let floor = (p.floor_size * p.floor_size) as f64;
                vec![
                    term("the GL context and programs", "", 260.0 * MIB),
                    term("render targets", "image.width × image.height", 260.0 * px),
                    term(
                        "illumination volumes through the slabs",
                        "surface.cells",
                        2048.0 * cells,
                    ),
                    term(
                        "caustic atlases",
                        "surface_caustics.planes + reflection_planes, slice_size",
                        100.0 * tiles * slice,
                    ),
                    term(
                        "the floor's caustic target",
                        "surface_caustics.floor_size",
                        32.0 * floor,
                    ),
                ]
            }
        };
        Estimate { terms }
    }

    pub(crate) fn bytes(&self) -> f64 {
        self.terms.iter().map(|t| t.bytes).sum()
    }

    /// The largest term: what to lower first.
    pub(crate) fn largest(&self) -> Option<&Term> {
        self.terms.iter().max_by(|a, b| a.bytes.total_cmp(&b.bytes))
    }

    /// Refuses the scene when the estimate exceeds `available` bytes, naming the estimate, its
    /// largest term and the keys that drive it.
    pub(crate) fn check(&self, scene: &Scene, available: f64) -> Result<(), crate::Error> {
        let need = self.bytes();
        if need <= available {
            return Ok(());
        }
        let big = self.largest().expect("an estimate has terms");
        Err(crate::Error::Unsupported(format!(
            "scene `{}` needs an estimated {} of memory and this machine has {} available; \
             the most is {} ({}): lower {}",
            scene.name,
            gib(need),
            gib(available),
            big.what,
            gib(big.bytes),
            big.keys
        )))
    }
}

/// The memory this process may still take, bytes: the least of Linux's `MemAvailable`, what
/// its cgroup's `memory.max` leaves, and what its address-space limit (`ulimit -v`) leaves;
/// unbounded where none can be read (other systems).
pub(crate) fn available() -> f64 {
    let read = |p: &str| std::fs::read_to_string(p).ok();
    let field = |text: &str, key: &str| -> Option<f64> {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|v| v.split_whitespace().next()?.parse::<f64>().ok())
    };
    let meminfo = read("/proc/meminfo")
        .and_then(|s| field(&s, "MemAvailable:"))
        .map(|kb| kb * 1024.0);
    let cgroup = (|| {
        let max = read("/sys/fs/cgroup/memory.max")?.trim().parse::<f64>().ok()?;
        let used = read("/sys/fs/cgroup/memory.current")?.trim().parse::<f64>().ok()?;
        Some(max - used)
    })();
    let address_space = (|| {
        let limit = field(&read("/proc/self/limits")?, "Max address space")?;
        let used = field(&read("/proc/self/status")?, "VmSize:")? * 1024.0;
        Some(limit - used)
    })();
    [meminfo, cgroup, address_space]
        .into_iter()
        .flatten()
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

fn gib(bytes: f64) -> String {
    if bytes >= GIB {
        format!("{:.1} GiB", bytes / GIB)
    } else {
        format!("{:.0} MiB", bytes / MIB)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset(name: &str) -> Scene {
        Scene::load(name).unwrap()
    }

    #[test]
    fn presets_fit_a_small_machine() {
        for p in crate::scene::presets::PRESETS {
            let s = preset(p.name);
            let e = Estimate::of(&s);
            assert!(e.bytes() < 2.0 * GIB, "{}: {}", p.name, gib(e.bytes()));
            assert!(e.bytes() > 100.0 * MIB, "{}: {}", p.name, gib(e.bytes()));
            e.check(&s, 4.0 * GIB).unwrap();
        }
    }

    #[test]
    fn an_underwater_sea_of_600_by_540_cells_is_refused_naming_the_keys() {
        // The case: the `surface` preset switched to §4 with the camera under water.
        let preset = crate::scene::presets::find("surface").unwrap().toml;
        let text = format!("pipeline = \"underwater\"\n{preset}")
            .replace("position = [0.0, -14.0, 6.0]", "position = [0.0, -14.0, -2.0]");
        let s = Scene::from_toml(&text, "t").unwrap();
        let e = Estimate::of(&s);
        assert!(e.bytes() > 30.0 * GIB, "{}", gib(e.bytes()));
        let msg = e.check(&s, 24.0 * GIB).unwrap_err().to_string();
        assert!(msg.contains("surface.cells × underwater.planes"), "{msg}");
        assert!(msg.contains("GiB"), "{msg}");
    }

    #[test]
    fn grows_with_what_drives_it() {
        let mut s = preset("fig8a");
        let e0 = Estimate::of(&s).bytes();
        s.surface.cells = [128, 144];
        let e1 = Estimate::of(&s).bytes();
        s.underwater.planes *= 2;
        let e2 = Estimate::of(&s).bytes();
        s.image.width *= 2;
        let e3 = Estimate::of(&s).bytes();
        assert!(e0 < e1 && e1 < e2 && e2 < e3, "{e0} {e1} {e2} {e3}");
    }

    #[test]
    fn reads_the_machines_memory() {
        let a = available();
        assert!(a > 64.0 * MIB, "{a}");
    }
}
