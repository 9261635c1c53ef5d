//! Object models as world-space triangle meshes: the Utah teapot tessellated from Newell's 32
//! bicubic Bézier patches (analytic normals), the shipped guardian-lion statue (OBJ, smooth
//! normals computed here), or any OBJ file (tobj).
//!
//! An [`ObjectSpec`]'s `model` is `teapot`, `lion`, or a path to an OBJ file: a scene file's
//! relative path is joined to the file's folder when the scene is built
//! ([`Scene::from_file`](super::Scene::from_file)); here a relative path is resolved against
//! the current directory. The model is scaled by `scale`, rotated about x, then y, then z (`rotation`,
//! radians) and moved to `position`. Model conventions:
//! - `teapot`: Newell's units (about 6.5 wide, 3.15 high), z up, the base at z = 0 centred on
//!   the spout–handle axis (x).
//! - `lion`: the OBJ's y axis is its up axis; it is turned to z up and recentred so that the
//!   model origin is the centre of the bottom of its bounding box (units: about 110 across).
//! - other OBJ files: their own coordinates, unchanged; normals from the file if every vertex
//!   has one, else smooth (area-weighted) vertex normals.
//!
//! Errors (a missing or unreadable file, a broken OBJ, an empty mesh) name the file.
use std::io::BufReader;

use glam::{Mat3, Vec3};

use super::{ObjectSpec, SceneError};

mod teapot;
use teapot::teapot;

/// The guardian-lion statue, embedded (see `assets/models/README.md`).
const LION_OBJ: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/models/guardian-lion-statue.obj"
));

/// Teapot tessellation: quads per patch side.
const TEAPOT_RESOLUTION: usize = 10;

/// A triangle mesh (world space, metres, after [`load`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals (orientation as in the model; shading treats faces as two-sided).
    pub normals: Vec<Vec3>,
    /// Triangle list.
    pub indices: Vec<u32>,
}

impl TriangleMesh {
    /// Triangles in the mesh.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The triangles' corner positions, in index order.
    pub fn triangles(&self) -> impl Iterator<Item = [Vec3; 3]> + '_ {
        self.indices
            .chunks_exact(3)
            .map(|c| [0, 1, 2].map(|k| self.positions[c[k] as usize]))
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let init = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        self.positions.iter().fold(init, |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    }

    /// Appends `other` (indices offset).
    pub fn append(&mut self, other: &TriangleMesh) {
        let base = self.positions.len() as u32;
        self.positions.extend(&other.positions);
        self.normals.extend(&other.normals);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    fn transformed(mut self, spec: &ObjectSpec) -> TriangleMesh {
        let r = &spec.rotation;
        // x first, then y, then z: R = Rz Ry Rx.
        let rot = Mat3::from_rotation_z(r.z) * Mat3::from_rotation_y(r.y) * Mat3::from_rotation_x(r.x);
        for p in &mut self.positions {
            *p = rot * (*p * spec.scale) + spec.position;
        }
        for n in &mut self.normals {
            *n = (rot * *n).normalize_or(Vec3::Z);
        }
        self
    }
}

/// Loads `spec` as a world-space mesh.
pub fn load(spec: &ObjectSpec) -> Result<TriangleMesh, SceneError> {
    Ok(load_model(spec)?.transformed(spec))
}

/// The models of a scene's objects in their own units, loaded (parsed, tessellated) once and
/// placed per frame: an animation's frames only move them (§5 reads fig12b's statue from its
/// OBJ text and tessellates fig12a's teapot from its patches every frame otherwise).
#[derive(Clone, Debug, Default)]
pub struct ModelCache {
    models: Vec<(String, TriangleMesh)>,
}

impl ModelCache {
    /// Loads every model of `objects` not yet held.
    pub fn load(&mut self, objects: &[ObjectSpec]) -> Result<(), SceneError> {
        for o in objects {
            if !self.models.iter().any(|(n, _)| *n == o.model) {
                self.models.push((o.model.clone(), load_model(o)?));
            }
        }
        Ok(())
    }

    /// `spec` as a world-space mesh, as [`load`] gives it, from the held model (loaded when
    /// not held).
    pub fn placed(&self, spec: &ObjectSpec) -> Result<TriangleMesh, SceneError> {
        match self.models.iter().find(|(n, _)| *n == spec.model) {
            Some((_, m)) => Ok(m.clone().transformed(spec)),
            None => load(spec),
        }
    }
}

/// The model of `spec` in its own units, before its scale, rotation and position.
fn load_model(spec: &ObjectSpec) -> Result<TriangleMesh, SceneError> {
    let mesh = match spec.model.as_str() {
        "teapot" => teapot(TEAPOT_RESOLUTION).map_err(|m| parse_err("model `teapot`", m))?,
        "lion" => {
            let m = parse_obj(LION_OBJ, "model `lion` (assets/models/guardian-lion-statue.obj)")?;
            lion_frame(m)
        }
        path => {
            let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
                file: format!("object model `{path}`"),
                source,
            })?;
            parse_obj(&text, &format!("object model `{path}`"))?
        }
    };
    Ok(mesh)
}

fn parse_err(file: &str, message: impl Into<String>) -> SceneError {
    SceneError::Parse {
        file: file.to_string(),
        message: message.into(),
    }
}

/// Parses OBJ text (all its models merged, triangulated).
fn parse_obj(text: &str, file: &str) -> Result<TriangleMesh, SceneError> {
    let opts = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj_buf(&mut BufReader::new(text.as_bytes()), &opts, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| parse_err(file, format!("not a valid OBJ file: {e}")))?;
    let mut out = TriangleMesh::default();
    for m in &models {
        let mesh = &m.mesh;
        let positions: Vec<Vec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect();
        let has_normals = mesh.normals.len() == mesh.positions.len() && !mesh.normals.is_empty();
        let mut part = TriangleMesh {
            normals: Vec::new(),
            indices: mesh.indices.clone(),
            positions,
        };
        part.normals = if has_normals {
            mesh.normals
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2]).normalize_or(Vec3::Z))
                .collect()
        } else {
            smooth_normals(&part.positions, &part.indices)
        };
        out.append(&part);
    }
    if out.triangle_count() == 0 {
        return Err(parse_err(file, "the OBJ file has no triangles"));
    }
    if out.positions.iter().any(|p| !p.is_finite()) {
        return Err(parse_err(file, "the OBJ file has non-finite vertex coordinates"));
    }
    Ok(out)
}

/// Area-weighted vertex normals (the cross product of each face's edges, summed per vertex).
pub(crate) fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| positions[i as usize]);
        let f = (b - a).cross(c - a); // |f| = 2 × area
        for &i in t {
            n[i as usize] += f;
        }
    }
    n.into_iter().map(|v| v.normalize_or(Vec3::Z)).collect()
}

/// The lion: y up → z up (rotation +90° about x), origin at the centre of the bottom face of
/// the bounding box.
fn lion_frame(mut m: TriangleMesh) -> TriangleMesh {
    let rot = Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2);
    for p in &mut m.positions {
        *p = rot * *p;
    }
    for n in &mut m.normals {
        *n = rot * *n;
    }
    let (lo, hi) = m.bounds();
    let origin = Vec3::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y), lo.z);
    for p in &mut m.positions {
        *p -= origin;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(model: &str) -> ObjectSpec {
        ObjectSpec {
            model: model.into(),
            position: Vec3::new(1.0, 2.0, -5.0),
            scale: 0.5,
            rotation: Vec3::new(0.0, 0.0, std::f32::consts::FRAC_PI_2),
            albedo: 0.5,
            albedo_below_water: None,
        }
    }

    /// The cache places a held model exactly as `load` does, moved or not, and keeps it:
    /// an OBJ file deleted after `ModelCache::load` still places (nothing is read per frame);
    /// one never loaded is read then, and a missing one is the usual error.
    #[test]
    fn model_cache_places_what_load_gives_without_reading_again() {
        let dir = std::env::temp_dir().join(format!("waterlight-cache-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tri.obj");
        std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let obj = spec(path.to_str().unwrap());
        let mut cache = ModelCache::default();
        cache.load(&[obj.clone(), spec("teapot")]).unwrap();
        assert_eq!(cache.placed(&spec("teapot")).unwrap(), load(&spec("teapot")).unwrap());
        let first = load(&obj).unwrap();
        std::fs::remove_file(&path).unwrap();
        let mut moved = obj.clone();
        moved.position.z += 1.0;
        let placed = cache.placed(&moved).unwrap();
        assert_eq!(placed.indices, first.indices);
        for (p, q) in placed.positions.iter().zip(&first.positions) {
            assert_eq!(*p, *q + Vec3::Z);
        }
        assert!(load(&obj).is_err(), "the file is gone");
        assert!(
            ModelCache::default().placed(&obj).is_err(),
            "not held: read, and missing"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn teapot_has_32_patches_and_unit_normals() {
        let m = teapot(4).unwrap();
        assert_eq!(m.positions.len(), 32 * 25);
        assert_eq!(m.triangle_count(), 32 * 32);
        assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
        let (lo, hi) = m.bounds();
        assert!((lo.z - 0.0).abs() < 1e-4 && (hi.z - 3.15).abs() < 1e-3, "{lo} {hi}");
    }

    #[test]
    fn transform_scales_rotates_then_moves() {
        let (lo0, hi0) = teapot(TEAPOT_RESOLUTION).unwrap().bounds();
        let (lo, hi) = load(&spec("teapot")).unwrap().bounds();
        // The spout (+x in Newell's units) turns to +y after 90° about z; scale 0.5; moved.
        assert!((hi.y - (2.0 + 0.5 * hi0.x)).abs() < 1e-4, "{hi} vs {hi0}");
        assert!((lo.x - (1.0 - 0.5 * hi0.y)).abs() < 1e-4, "{lo} vs {hi0}");
        assert!((lo.z - (-5.0 + 0.5 * lo0.z)).abs() < 1e-4, "{lo}");
    }

    #[test]
    fn lion_stands_on_its_base() {
        let m = load(&spec("lion")).unwrap();
        assert_eq!(m.triangle_count(), 19994);
        let (lo, _) = m.bounds();
        assert!((lo.z + 5.0).abs() < 1e-3);
    }

    #[test]
    fn errors_name_the_file() {
        let e = load(&spec("/nonexistent/dir/model.obj")).unwrap_err().to_string();
        assert!(e.contains("/nonexistent/dir/model.obj"), "{e}");
        let e = parse_obj("v 0 0 0\nv 1 0 0\n", "empty.obj").unwrap_err().to_string();
        assert!(e.contains("empty.obj") && e.contains("no triangles"), "{e}");
        let e = parse_obj("v 0 0 0\nf 1 2 3\n", "broken.obj").unwrap_err().to_string();
        assert!(e.contains("broken.obj"), "{e}");
    }

    #[test]
    fn smooth_normals_of_a_flat_square_point_up() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let n = smooth_normals(&p, &[0, 1, 2, 0, 2, 3]);
        assert!(n.iter().all(|v| (*v - Vec3::Z).length() < 1e-6));
    }
}
