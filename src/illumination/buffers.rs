//! Flat buffers of the sub-volumes for the GL passes of §4.1 (tetrahedra, front faces
//! accumulated), §4.2 (the corners whose convex hulls the stencil test draws,
//! `water_light::caustics`) and §5.1 (sample planes); Iwasaki et al., CGF 21(4) 2002 and CGF
//! 22(3) 2003.
//!
//! Vertex `(volume * levels + level) * 3 + corner` is corner `corner` of volume `volume`'s
//! cross-section at `level` (0: the surface triangle). Slab s of a volume uses its levels s
//! (top) and s + 1 (bottom), so the slabs of one volume share their cut triangles but
//! neighbouring volumes do not share vertices (their irradiances differ: A_h is per volume).

use super::topology::{oriented_faces, oriented_tets};
use super::IlluminationVolumes;

/// Bands per GL attribute: irradiances go up as vec4s, zero-padded.
pub const BAND_GROUP: usize = 4;

/// Vertex arrays of all sub-volume vertices.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabVertices {
    /// Number of vertices.
    pub count: usize,
    /// Number of vec4 band groups per vertex: ⌈bands / 4⌉.
    pub band_groups: usize,
    /// x, y, z per vertex.
    pub positions: Vec<f32>,
    /// The vertex's refracted unit ray direction (x, y, z; z < 0) per vertex; the volume's mean
    /// direction is [`IlluminationVolumes::mean_direction`].
    pub directions: Vec<f32>,
    /// E_h per vertex as `band_groups` vec4s: `e_h[(vertex * band_groups + g) * 4 + i]` is band
    /// 4 g + i (0 past the last band).
    pub e_h: Vec<f32>,
    /// E_⊥ = E_h / |r.z|, same layout as `e_h`.
    pub e_perp: Vec<f32>,
}

impl SlabVertices {
    /// No vertices, `band_groups` vec4s of bands each.
    pub fn empty(band_groups: usize) -> SlabVertices {
        SlabVertices {
            count: 0,
            band_groups,
            positions: Vec::new(),
            directions: Vec::new(),
            e_h: Vec::new(),
            e_perp: Vec::new(),
        }
    }

    /// Appends `other`'s vertices (same band groups).
    pub fn append(&mut self, other: &SlabVertices) {
        debug_assert_eq!(self.band_groups, other.band_groups);
        self.count += other.count;
        self.positions.extend_from_slice(&other.positions);
        self.directions.extend_from_slice(&other.directions);
        self.e_h.extend_from_slice(&other.e_h);
        self.e_perp.extend_from_slice(&other.e_perp);
    }
}

impl IlluminationVolumes {
    /// Positions, directions and per-band irradiances of every sub-volume vertex.
    pub fn slab_vertices(&self) -> SlabVertices {
        let count = self.slab_vertex_count();
        let groups = self.bands.div_ceil(BAND_GROUP);
        let width = groups * BAND_GROUP;
        let mut out = SlabVertices {
            count,
            band_groups: groups,
            positions: Vec::with_capacity(3 * count),
            directions: Vec::with_capacity(3 * count),
            e_h: vec![0.0; width * count],
            e_perp: vec![0.0; width * count],
        };
        let levels = self.level_count();
        let mut idx = 0;
        for t in 0..self.tris.len() {
            for k in 0..levels {
                for corner in 0..3 {
                    let v = self.tris[t][corner] as usize;
                    out.positions.extend(self.level_position(v, k).to_array());
                    out.directions.extend(self.ray_dir[v].to_array());
                    for b in 0..self.bands {
                        let e = self.e_h(t, k, corner, b);
                        out.e_h[idx * width + b] = e;
                        out.e_perp[idx * width + b] = e / self.ray_dir[v].z.abs();
                    }
                    idx += 1;
                }
            }
        }
        out
    }

    /// GL indices of the two cut triangles bounding slab `s` of volume `t`: local corners
    /// 0..3 map to level s, 3..6 to level s + 1.
    fn local_to_global(&self, t: usize, s: usize) -> impl Fn(usize) -> u32 {
        let levels = self.level_count();
        let top = ((t * levels + s) * 3) as u32;
        // Level s + 1 of the same volume starts 3 vertices after level s.
        move |i| top + i as u32
    }

    /// The closed triangle surface of every sub-volume, 8 triangles (24 indices) per slab in
    /// slab order (`volume * planes + slab`), CCW seen from outside (positive signed volume,
    /// also after focusing flipped the cross-section; see the module docs): the outer faces of
    /// its tetrahedra.
    pub fn slab_faces(&self) -> Vec<u32> {
        let mut out = Vec::with_capacity(24 * self.slab_count());
        for t in 0..self.tris.len() {
            for s in 0..self.planes.len() {
                let map = self.local_to_global(t, s);
                for f in oriented_faces(self.tris[t], self.slab_orientation(t, s)) {
                    out.extend(f.map(&map));
                }
            }
        }
        out
    }

    /// The 3 tetrahedra of every sub-volume (slab order), as GL vertex indices, each with the
    /// slab's orientation (positive volume when the slab is not twisted by a focus).
    pub fn tetrahedra(&self) -> Vec<[u32; 4]> {
        let mut out = Vec::with_capacity(3 * self.slab_count());
        for t in 0..self.tris.len() {
            for s in 0..self.planes.len() {
                let map = self.local_to_global(t, s);
                for tet in oriented_tets(self.tris[t], self.slab_orientation(t, s)) {
                    out.push(tet.map(&map));
                }
            }
        }
        out
    }
}

impl IlluminationVolumes {
    fn push_vertex(&self, out: &mut SlabVertices, t: usize, level: usize, corner: usize) {
        let width = out.band_groups * BAND_GROUP;
        let v = self.tris[t][corner] as usize;
        let idx = out.count;
        out.positions.extend(self.level_position(v, level).to_array());
        out.directions.extend(self.ray_dir[v].to_array());
        out.e_h.resize(width * (idx + 1), 0.0);
        out.e_perp.resize(width * (idx + 1), 0.0);
        for b in 0..self.bands {
            let e = self.e_h(t, level, corner, b);
            out.e_h[idx * width + b] = e;
            out.e_perp[idx * width + b] = e / self.ray_dir[v].z.abs();
        }
        out.count += 1;
    }

    /// No vertices yet, with room for `n`.
    fn empty_vertices(&self, n: usize) -> SlabVertices {
        let width = self.bands.div_ceil(BAND_GROUP) * BAND_GROUP;
        SlabVertices {
            count: 0,
            band_groups: self.bands.div_ceil(BAND_GROUP),
            positions: Vec::with_capacity(3 * n),
            directions: Vec::with_capacity(3 * n),
            e_h: Vec::with_capacity(width * n),
            e_perp: Vec::with_capacity(width * n),
        }
    }

    /// The cross-sections S′ of volumes `volumes` at `level` (§5.1: where each volume meets a
    /// sample plane), 3 vertices per triangle in the volume's corner order.
    pub fn level_triangles(&self, volumes: &[usize], level: usize) -> SlabVertices {
        let mut out = self.empty_vertices(3 * volumes.len());
        for &t in volumes {
            for corner in 0..3 {
                self.push_vertex(&mut out, t, level, corner);
            }
        }
        out
    }

    /// The vertices of the slabs `slabs` (as (volume, slab) pairs; §5 draws only those near
    /// the objects), 6 a slab: its top corners, then its bottom ones.
    pub fn slab_subset(&self, slabs: &[(usize, usize)]) -> SlabVertices {
        let mut vertices = self.empty_vertices(6 * slabs.len());
        for &(t, s) in slabs {
            for corner in 0..6 {
                self.push_vertex(&mut vertices, t, s + corner / 3, corner % 3);
            }
        }
        vertices
    }

    /// Lets no light in at the surface vertices marked `true` (their transmittance, or
    /// reflectance for reflected volumes, becomes 0): the vertices an object shadows from the sun.
    pub fn block_vertices(&mut self, blocked: &[bool]) {
        for (v, _) in blocked.iter().enumerate().filter(|(_, &b)| b) {
            for b in 0..self.bands {
                self.transmittance[v * self.bands + b] = 0.0;
            }
        }
    }
}
