//! The slabs' passes of §5: the sliced object images under the water with their caustics
//! (§5.1), the floor's image, and the vertical slices above the water for the reflection (§5.2).

use super::frame::{Frame, Volumes};
use super::passes::{ADD, DEPTH_DRAW};
use super::programs::shadow_values;
use super::{Group, SurfaceCaustics};
use crate::gl::*;
use crate::illumination::SlabVertices;
use crate::kit::mesh_arrays_geometry;
use crate::kit::Timer;
use crate::scene::BottomPattern;

/// The vertices of band group `g`: position, direction, E (E_h or E_⊥) as a vec4.
fn group_geometry(
    ctx: &Context,
    name: &str,
    v: &SlabVertices,
    e: &[f32],
    g: usize,
    indices: Option<&[u32]>,
) -> Result<Option<Geometry>, GlError> {
    if v.count == 0 {
        return Ok(None);
    }
    let w = v.band_groups * 4;
    let mut eg = Vec::with_capacity(4 * v.count);
    for i in 0..v.count {
        eg.extend_from_slice(&e[i * w + g * 4..i * w + g * 4 + 4]);
    }
    Geometry::new(
        ctx,
        name,
        Primitive::Triangles,
        &[(0, 3, &v.positions), (1, 3, &v.directions), (2, 4, &eg)],
        indices,
    )
    .map(Some)
}

/// The objects with, per slab of each stack, only the triangles that slab can hold
/// ([`super::slices::Stack::slab_triangles`]): each slab's pass draws its index range, not the
/// whole mesh once a slab (fig12b's statue: 12 + 16 slabs × its triangles before). Also the
/// whole mesh, and the triangles reaching under z = 0 and those reaching above it (the shadow
/// maps of the parts under and above the water): one upload of the objects a frame.
pub(super) struct SlicedObjects {
    pub geometry: Option<Geometry>,
    /// (first index, index count) of every triangle.
    pub all: (usize, usize),
    /// Per slab (first index, index count): the refraction stack's, then the reflection's.
    under: Vec<(usize, usize)>,
    above: Vec<(usize, usize)>,
    /// (first index, index count) of the triangles reaching under z = 0, and above it.
    pub below_water: (usize, usize),
    pub above_water: (usize, usize),
    /// (first index, index count) of the triangles the view draws: all but those the surface
    /// mesh certainly hides ([`Frame::hidden_under_the_surface`]; they lost the depth test).
    pub seen: (usize, usize),
}

impl SlicedObjects {
    pub fn new(ctx: &Context, fr: &Frame) -> Result<SlicedObjects, GlError> {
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

impl SurfaceCaustics {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn refraction_slices(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        vols: &Volumes,
        objects: &SlicedObjects,
        g: &Group,
        gi: usize,
    ) -> Result<(), crate::Error> {
        let t = &self.targets;
        let pr = &self.programs;
        let p = &self.scene.surface_caustics;
        let st = &fr.under;
        timer.time(ctx, "refraction slices", || {
            // Every sample plane's cross-sections in one upload, each plane a vertex range.
            let mut ranges = Vec::with_capacity(vols.slabs.len());
            let mut all = SlabVertices::empty(vols.slabs.first().map_or(1, |v| v.band_groups));
            for v in &vols.slabs {
                ranges.push((all.count, v.count));
                all.append(v);
            }
            let geo = group_geometry(ctx, "cross-sections S′ of every sample plane", &all, &all.e_h, gi, None)?;
            // One pass: plane j's cross-sections into tile j of the caustic atlas.
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "slabs: cross-sections S′",
                    thesis: "§5.1: triangles where the illumination volumes meet each sample plane (the slabs' boundaries), intensity E_h (flux conservation, attenuation), additive, plane j into tile j",
                    target: &t.caustic,
                    // Per tile only the texels the object images can read are cleared
                    // (`PlaneMasks::marked_texels`; ~30% of the atlas on fig12a and fig12b):
                    // the cross-sections drawn outside them add to texels nothing reads.
                    clear: Clear::NONE,
                    state: ADD,
                },
            )?;
            for (k, &(first, count)) in ranges.iter().enumerate() {
                let Some([x, y, w, h]) = vols.read_texels[k] else {
                    continue; // nothing reads this plane: none of its cross-sections was kept
                };
                pass.clear_color_rect([x, y + k * st.size, w, h], [0.0; 4]);
                if let (Some(geo), true) = (&geo, count > 0) {
                    let mut cu: Vec<(&str, Uniform)> = st.slice_uniforms(k, p.planes + 1).to_vec();
                    cu.push(("tile_px", Uniform::Int(st.size as i32)));
                    pass.draw_range_raw(&pr.cross_section, geo, &cu, first, count)?;
                }
            }
            pass.end()?;
            // One pass: slab k's objects, lit by tile k's caustic, into tile k of the images.
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "slabs: sliced object images",
                    thesis: "§5.1: the object surface between two sample planes projected onto the plane, lit by the caustic stored there, slab k into tile k",
                    target: &t.under,
                    clear: Clear::DEPTH_STENCIL,
                    state: DEPTH_DRAW,
                },
            )?;
            // The radiance (attachment 0) is read only where the aux image says a slab holds
            // object surface (stacks.glsl), so only the aux image is cleared.
            pass.clear_attachment(1, [0.0; 4]);
            for k in 0..st.count {
                let (lo, hi) = st.slab(k);
                let mut ou: Vec<(&str, Uniform)> = st.slab_uniforms(k, p.planes).to_vec();
                ou.extend([
                    ("tile_px", Uniform::Int(st.size as i32)),
                    ("slab", Uniform::Vec2([lo, hi])),
                    ("flat_dir", Uniform::Vec3(fr.flat_dir.to_array())),
                    ("proj_dir", Uniform::Vec3(st.proj.to_array())),
                    ("caustic_e", Uniform::Texture(t.caustic.color_at(0))),
                    ("caustic_dir", Uniform::Texture(t.caustic.color_at(1))),
                    ("attenuation", Uniform::Vec4(g.c)),
                    ("ambient0", Uniform::Vec4(g.ambient0)),
                    ("k_d", Uniform::Vec4(g.k_d)),
                ]);
                ou.extend(shadow_values("water", &fr.water_frame, &t.water_shadow));
                if let (Some(o), Some(&(first, count))) = (&objects.geometry, objects.under.get(k)) {
                    pass.draw_range_raw(&pr.object_under, o, &ou, first, count)?;
                }
            }
            pass.end()?;
            Ok(())
        })?;
        let geo = timer.time(ctx, "floor cross-sections upload", || match &vols.floor {
            Some(f) => group_geometry(ctx, "floor cross-sections S′", f, &f.e_h, gi, None),
            None => Ok(None),
        })?;
        timer.time(ctx, "floor caustics", || {
            let frame = super::slices::Stack::floor(&self.scene, fr.floor_depth);
            let mut cu: Vec<(&str, Uniform)> = frame.slice_uniforms(0, 1).to_vec();
            cu.push(("tile_px", Uniform::Int(p.floor_size as i32)));
            let draws: Vec<Draw> = geo.iter().map(|o| (&pr.floor_cross_section, o, &cu[..])).collect();
            // The view evaluates the floor's radiance from this target where a refracted ray
            // meets the floor (`floor_radiance` in water_shade.glsl): on fig12b a floor image of
            // all its 1024² texels took ~20 ms, for the ~200 000 pixels that read one.
            run(
                ctx,
                (
                    "floor: cross-sections S′",
                    "§5.1: the illumination volumes cut at the floor's depth, additive",
                ),
                &t.floor_caustic,
                Clear::ALL,
                ADD,
                &draws,
            )
        })?;
        Ok(())
    }

    /// 1 when the floor carries sand ripple marks.
    pub(super) fn floor_pattern(&self) -> i32 {
        self.scene
            .bottom
            .material()
            .is_some_and(|(_, p)| p == BottomPattern::Ripples) as i32
    }

    pub(super) fn reflection_slices(
        &self,
        ctx: &Context,
        timer: &mut Timer,
        fr: &Frame,
        objects: &SlicedObjects,
        g: &Group,
    ) -> Result<(), crate::Error> {
        let t = &self.targets;
        let pr = &self.programs;
        let p = &self.scene.surface_caustics;
        let st = &fr.above;
        if st.count == 0 {
            return Ok(()); // nothing above the water: the view never reads these images
        }
        timer.time(ctx, "reflection slices", || {
            // One pass: slab j's objects into tile j.
            let mut pass = Pass::begin(
                ctx,
                PassDesc {
                    name: "reflection slabs: sliced object images",
                    thesis: "§5.2: the objects above the water between two vertical planes, seen along the camera's horizontal direction, for the reflection mapping, slab j into tile j",
                    target: &t.above,
                    clear: Clear::DEPTH_STENCIL,
                    state: DEPTH_DRAW,
                },
            )?;
            pass.clear_attachment(1, [0.0; 4]); // as the slabs' images: only aux is read unwritten
            for j in 0..st.count {
                let (lo, hi) = st.slab(j);
                let mut ou: Vec<(&str, Uniform)> = st.slab_uniforms(j, p.reflection_planes).to_vec();
                ou.extend([
                    ("tile_px", Uniform::Int(st.size as i32)),
                    ("slab", Uniform::Vec2([lo, hi])),
                    ("sun_dir", Uniform::Vec3(self.light.sun_dir.to_array())),
                    ("e_sun", Uniform::Vec4(g.e_sun)),
                    ("e_air", Uniform::Vec4(g.e_air)),
                ]);
                ou.extend(shadow_values("sun", &fr.sun_frame, &t.sun_shadow));
                if let (Some(o), Some(&(first, count))) = (&objects.geometry, objects.above.get(j)) {
                    pass.draw_range_raw(&pr.object_above, o, &ou, first, count)?;
                }
            }
            pass.end()?;
            Ok(())
        })?;
        Ok(())
    }
}
