//! What the §5 reference's rays meet besides the surface mesh: the objects (merged into one
//! BVH, exact ray–triangle intersection, interpolated shading normals and per-vertex albedo)
//! and the floor, the exact plane z = −depth of `Bottom::Constant` (no triangulation).
use glam::{Vec2, Vec3};

use crate::reference::underwater::bvh::Bvh;
use crate::scene::geometry::SceneGeometry;
use crate::scene::models::TriangleMesh;
use crate::scene::{Bottom, Scene, SceneError};

/// A ray's hit with an object.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ObjectHit {
    /// Ray parameter (metres for a unit direction) and the point.
    pub(crate) t: f32,
    pub(crate) p: Vec3,
    /// Unit geometric normal of the hit triangle, turned toward the ray's origin (n·d < 0).
    pub(crate) ng: Vec3,
    /// Unit interpolated shading normal, turned to the same side as `ng`.
    pub(crate) ns: Vec3,
    /// Lambertian albedo (the same in every band).
    pub(crate) albedo: f32,
}

/// The objects of the scene as one triangle set.
pub(crate) struct Objects {
    bvh: Bvh,
    mesh: TriangleMesh,
    albedo: Vec<f32>,
    /// Highest z of any object (−∞ without objects).
    pub(crate) top: f32,
}

impl Objects {
    pub(crate) fn new(scene: &Scene) -> Result<Objects, crate::Error> {
        let g = SceneGeometry::build(scene)?;
        let m = g.objects;
        let tris = m.triangles().collect();
        let top = m.positions.iter().map(|p| p.z).fold(f32::NEG_INFINITY, f32::max);
        Ok(Objects {
            bvh: Bvh::new(tris),
            mesh: m,
            albedo: g.object_albedo,
            top,
        })
    }

    /// Nearest hit with t in (t_min, t_max) of the ray o + t d (d unit).
    pub(crate) fn hit(&self, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> Option<ObjectHit> {
        let h = self.bvh.intersect(o, d, t_min, t_max)?;
        let c = &self.mesh.indices[3 * h.tri..3 * h.tri + 3];
        let [p0, p1, p2] = self.bvh.tris[h.tri];
        let mut ng = (p1 - p0).cross(p2 - p0).normalize_or(Vec3::Z);
        if ng.dot(d) > 0.0 {
            ng = -ng;
        }
        let w = [1.0 - h.u - h.v, h.u, h.v];
        let mut ns = (0..3)
            .map(|k| self.mesh.normals.get(c[k] as usize).copied().unwrap_or(ng) * w[k])
            .sum::<Vec3>()
            .normalize_or(ng);
        if ns.dot(ng) < 0.0 {
            ns = -ns;
        }
        Some(ObjectHit {
            t: h.t,
            p: o + d * h.t,
            ng,
            ns,
            albedo: self.albedo[c[0] as usize],
        })
    }

    /// The objects' vertices.
    pub(crate) fn positions(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.mesh.positions.iter().copied()
    }

    /// The objects' surface under z = 0 as points: the vertices under it and where edges cross
    /// it (a face reaching from above the water down has no vertex near the waterline).
    pub(crate) fn submerged_points(&self) -> Vec<Vec3> {
        let mut out: Vec<Vec3> = self.positions().filter(|p| p.z < 0.0).collect();
        for t in self.mesh.triangles() {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if (a.z < 0.0) != (b.z < 0.0) {
                    out.push(a + (b - a) * (a.z / (a.z - b.z)));
                }
            }
        }
        out
    }

    /// Whether anything lies on the ray for t in (t_min, t_max).
    pub(crate) fn blocks(&self, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> bool {
        self.bvh.intersect(o, d, t_min, t_max).is_some()
    }
}

/// The floor of §5: None for infinitely deep water, else its depth (positive metres).
pub(crate) fn floor_depth(scene: &Scene) -> Result<Option<f32>, crate::Error> {
    match scene.bottom {
        Bottom::Infinite => Ok(None),
        Bottom::Constant { depth, .. } => Ok(Some(depth)),
        Bottom::Slope { .. } | Bottom::HeightMap { .. } => Err(SceneError::Invalid {
            file: scene.name.clone(),
            key: "bottom.kind".into(),
            expected: "\"constant\" or \"infinite\" for the surface_caustics reference".into(),
            found: "a sloped or height-map floor".into(),
        }
        .into()),
    }
}

/// Parameter of the ray o + t d (d unit) where it meets the floor plane z = −depth going
/// down, None when it does not.
pub(crate) fn floor_hit(depth: Option<f32>, o: Vec3, d: Vec3) -> Option<f32> {
    let depth = depth?;
    if d.z >= 0.0 {
        return None;
    }
    let t = (-depth - o.z) / d.z;
    (t >= 0.0).then_some(t)
}

/// The floor's albedo at (x, y) in one band: the band's albedo times the pattern.
pub(crate) fn floor_albedo(scene: &Scene, band_albedo: f32, p: Vec2) -> f32 {
    band_albedo * crate::scene::geometry::floor_pattern(&scene.bottom, p)
}
