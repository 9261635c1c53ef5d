//! The objects of a frame as one GL geometry with the index ranges every pass draws: the
//! whole mesh, per slab of each stack only the triangles that slab can hold
//! ([`super::slices::Stack::slab_triangles`]), the triangles reaching under z = 0 and those reaching above it
//! (the shadow maps of the parts under and above the water), and those the view can see.
use super::frame::Frame;
use crate::gl::{Context, Geometry, GlError};
use crate::kit::mesh_arrays_geometry;

/// The objects uploaded once a frame, and the index ranges (first index, index count) of
/// their triangles that each pass draws.
pub(super) struct SlicedObjects {
    /// None without objects.
    pub geometry: Option<Geometry>,
    /// Every triangle.
    pub all: (usize, usize),
    /// Per slab of the refraction stack, and of the reflection stack.
    pub under: Vec<(usize, usize)>,
    pub above: Vec<(usize, usize)>,
    /// The triangles reaching under z = 0, and above it.
    pub below_water: (usize, usize),
    pub above_water: (usize, usize),
    /// The triangles the view draws: all but those the surface mesh certainly hides
    /// ([`Frame::hidden_under_the_surface`]; they would lose the depth test).
    pub seen: (usize, usize),
}

impl SlicedObjects {
    /// The objects of frame `fr`, uploaded.
    pub(super) fn new(ctx: &Context, fr: &Frame) -> Result<SlicedObjects, GlError> {
        let mut indices = fr.objects.indices.clone();
        let all = (0, indices.len());
        let under = fr.under.slab_triangles(&fr.objects, true, &mut indices);
        let above = fr.above.slab_triangles(&fr.objects, false, &mut indices);
        let mut side = |below: bool| {
            let first = indices.len();
            for (t, c) in fr.objects.triangles().enumerate() {
                // The shader keeps z = 0 on both sides.
                if c.iter().any(|q| if below { q.z <= 0.0 } else { q.z >= 0.0 }) {
                    indices.extend_from_slice(&fr.objects.indices[3 * t..3 * t + 3]);
                }
            }
            (first, indices.len() - first)
        };
        let (below_water, above_water) = (side(true), side(false));
        let first = indices.len();
        for (t, c) in fr.objects.triangles().enumerate() {
            if !fr.hidden_under_the_surface(&c) {
                indices.extend_from_slice(&fr.objects.indices[3 * t..3 * t + 3]);
            }
        }
        let seen = (first, indices.len() - first);
        let geometry = match indices.is_empty() {
            true => None,
            false => Some(mesh_arrays_geometry(
                ctx,
                "objects (whole, by slab, by side of the water)",
                &fr.objects.positions,
                &fr.objects.normals,
                &indices,
                &fr.albedo,
            )?),
        };
        Ok(SlicedObjects {
            geometry,
            all,
            under,
            above,
            below_water,
            above_water,
            seen,
        })
    }
}
