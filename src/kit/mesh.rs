//! Triangle meshes as GL geometry: position (location 0), normal (1), albedo (2) per vertex.
use crate::gl::{Context, Geometry, GlError, Primitive};
use crate::scene::models::TriangleMesh;

/// A triangle mesh as GL geometry: position (location 0), normal (1), albedo (2) per vertex.
pub(crate) fn mesh_geometry(ctx: &Context, name: &str, m: &TriangleMesh, albedo: &[f32]) -> Result<Geometry, GlError> {
    mesh_arrays_geometry(ctx, name, &m.positions, &m.normals, &m.indices, albedo)
}

/// [`mesh_geometry`] from the arrays themselves (a surface mesh, without copying it into a
/// [`TriangleMesh`]).
pub(crate) fn mesh_arrays_geometry(
    ctx: &Context,
    name: &str,
    positions: &[glam::Vec3],
    normals: &[glam::Vec3],
    indices: &[u32],
    albedo: &[f32],
) -> Result<Geometry, GlError> {
    let pos: Vec<f32> = positions.iter().flat_map(|p| p.to_array()).collect();
    let nrm: Vec<f32> = normals.iter().flat_map(|p| p.to_array()).collect();
    Geometry::new(
        ctx,
        name,
        Primitive::Triangles,
        &[(0, 3, &pos), (1, 3, &nrm), (2, 1, albedo)],
        Some(indices),
    )
}
