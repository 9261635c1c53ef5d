//! §5.1's caustics at the sample planes and at the floor: the triangles S′ where the
//! illumination volumes meet a plane, drawn additively (ONE, ONE) with their horizontal
//! irradiance E_h (flux conservation and attenuation, `crate::illumination`) into the plane's
//! tile of the caustic atlas (E_h of four bands, and the flux-weighted ray direction Σ w r,
//! Σ w with w = Σ_bands E_h), or into the floor's target (E_h only, over the surface's
//! extent; the view evaluates the floor's radiance from it where a refracted ray meets the
//! floor). `glsl/surface_caustics/slice.vert` + `cross_section.frag`. Cross-sections under a
//! texel arrive splatted into one texel ([`super::splat`]).
use super::slices::{SliceUniforms, Stack};
use crate::gl::{Clear, Context, FloatTarget, Geometry, GlError, Pass, PassDesc, Primitive, Program, RenderState};
use crate::illumination::SlabVertices;
use crate::scene::SurfaceCausticsParams;

crate::uniforms! {
    /// The uniforms of `slice.vert` + `cross_section.frag`.
    pub(super) struct CrossSectionUniforms {
        /// Where the plane's tile lies ([`Stack::slice_uniforms`]).
        pub slice: SliceUniforms,
        /// Texels per side of a tile (`tile.glsl`).
        pub tile_px: i32,
    }
}

/// The caustic atlas of the sample planes and the floor's caustic target, and their program.
pub(super) struct CrossSections {
    /// Into the atlas: E_h and the flux-weighted direction (DIRECTION 1).
    planes: Program<CrossSectionUniforms>,
    /// Into the floor's target: E_h only (DIRECTION 0).
    floor: Program<CrossSectionUniforms>,
    /// One tile of `slice_size`² texels a sample plane j = 0 … planes (attachment 0: E_h,
    /// W m⁻² nm⁻¹; 1: the flux-weighted direction).
    pub atlas: FloatTarget,
    /// `floor_size`² texels over the surface's extent: E_h at the floor's depth.
    pub floor_caustic: FloatTarget,
}

impl CrossSections {
    /// The programs and the targets for the parameters `p`.
    pub(super) fn new(ctx: &Context, p: &SurfaceCausticsParams) -> Result<CrossSections, GlError> {
        let tile = crate::glsl!("surface_caustics/tile.glsl");
        let frag = || crate::glsl!("surface_caustics/cross_section.frag").with_libraries(&[tile]);
        let slice = || crate::glsl!("surface_caustics/slice.vert");
        let s = p.slice_size;
        Ok(CrossSections {
            planes: Program::new(ctx, slice(), frag())?,
            floor: Program::new(ctx, slice(), frag().define("DIRECTION", 0))?,
            atlas: FloatTarget::with_attachments(
                ctx,
                "sample-plane caustics (E_h, direction), one tile a plane",
                s,
                s * (p.planes + 1),
                2,
            )?,
            floor_caustic: FloatTarget::new(ctx, "floor caustics (E_h)", p.floor_size, p.floor_size)?,
        })
    }

    /// Every sample plane's cross-sections (`planes[j]` of stack `stack`'s plane j, band group
    /// `group`) in one upload and one pass, plane j into tile j of the atlas's `tiles`. Per
    /// tile only the texels the sliced object images read (`read[j]`, x, y, width, height;
    /// None: nothing reads the plane) are cleared and drawn into: the cross-sections drawn
    /// outside them add to texels nothing reads.
    pub(super) fn planes(
        &self,
        ctx: &Context,
        stack: &Stack,
        tiles: usize,
        (planes, read): (&[SlabVertices], &[Option<[usize; 4]>]),
        group: usize,
    ) -> Result<(), GlError> {
        let mut ranges = Vec::with_capacity(planes.len());
        let mut all = SlabVertices::empty(planes.first().map_or(1, |v| v.band_groups));
        for v in planes {
            ranges.push((all.count, v.count));
            all.append(v);
        }
        let geo = group_geometry(ctx, "cross-sections S′ of every sample plane", &all, group)?;
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "slabs: cross-sections S′",
                thesis: "§5.1: triangles where the illumination volumes meet each sample plane (the slabs' boundaries), intensity E_h (flux conservation, attenuation), additive, plane j into tile j",
                target: &self.atlas,
                clear: Clear::NONE,
                state: RenderState::ADDITIVE,
            },
        )?;
        for (k, &(first, count)) in ranges.iter().enumerate() {
            let Some([x, y, w, h]) = read[k] else {
                continue; // nothing reads this plane: none of its cross-sections was kept
            };
            pass.clear_color_rect([x, y + k * stack.size, w, h], [0.0; 4]);
            if let (Some(geo), true) = (&geo, count > 0) {
                let u = CrossSectionUniforms {
                    slice: stack.slice_uniforms(k, tiles),
                    tile_px: stack.size as i32,
                };
                pass.draw_range(&self.planes, geo, &u, first, count)?;
            }
        }
        pass.end()
    }

    /// The floor's cross-sections `floor` of band group `group` as a geometry (None: none).
    pub(super) fn upload_floor(
        ctx: &Context,
        floor: Option<&SlabVertices>,
        group: usize,
    ) -> Result<Option<Geometry>, GlError> {
        match floor {
            Some(f) => group_geometry(ctx, "floor cross-sections S′", f, group),
            None => Ok(None),
        }
    }

    /// The floor's cross-sections `geometry` ([`Self::upload_floor`]) into its target, seen
    /// straight down by the floor's frame `frame` ([`Stack::floor`]).
    pub(super) fn floor(&self, ctx: &Context, geometry: Option<&Geometry>, frame: &Stack) -> Result<(), GlError> {
        let mut pass = Pass::begin(
            ctx,
            PassDesc {
                name: "floor: cross-sections S′",
                thesis: "§5.1: the illumination volumes cut at the floor's depth, additive",
                target: &self.floor_caustic,
                clear: Clear::ALL,
                state: RenderState::ADDITIVE,
            },
        )?;
        if let Some(g) = geometry {
            let u = CrossSectionUniforms {
                slice: frame.slice_uniforms(0, 1),
                tile_px: frame.size as i32,
            };
            pass.draw(&self.floor, g, &u, 1)?;
        }
        pass.end()
    }
}

/// The vertices of band group `g`: position, ray direction, and E_h of the group's four bands.
fn group_geometry(ctx: &Context, name: &str, v: &SlabVertices, g: usize) -> Result<Option<Geometry>, GlError> {
    if v.count == 0 {
        return Ok(None);
    }
    let w = v.band_groups * 4;
    let mut eg = Vec::with_capacity(4 * v.count);
    for i in 0..v.count {
        eg.extend_from_slice(&v.e_h[i * w + g * 4..i * w + g * 4 + 4]);
    }
    Geometry::new(
        ctx,
        name,
        Primitive::Triangles,
        &[(0, 3, &v.positions), (1, 3, &v.directions), (2, 4, &eg)],
        None,
    )
    .map(Some)
}
