//! The face vertex arrays of the shafts' tetrahedra (`super`'s module docs): a tetrahedron's
//! Q, ∇Q and outward faces, the attributes a face's vertices carry (Q, the slope
//! ∇Q · (x − eye), the beam direction and t₀), and which tetrahedra can add to a pixel.
use glam::{Mat3, Mat4, Vec3};

use crate::scene::camera::CameraFrame;

/// A tetrahedron to draw: its GL vertex indices, Q at them, ∇Q (rows x, y, z; 4 bands) and its
/// four faces wound outward (local corners).
pub(super) struct Tet {
    pub(super) corners: [u32; 4],
    pub(super) q: [[f32; 4]; 4],
    pub(super) g: [[f32; 4]; 3],
    pub(super) faces: [[usize; 3]; 4],
}

impl Tet {
    /// The (unnormalised) outward normal of face `f`.
    pub(super) fn normal(&self, f: usize, p: &impl Fn(u32) -> Vec3) -> Vec3 {
        let [i, j, k] = self.faces[f].map(|c| p(self.corners[c]));
        (j - i).cross(k - i)
    }

    /// The face whose corners are the GL vertices `key` (ascending).
    pub(super) fn face_with(&self, key: [u32; 3]) -> Option<usize> {
        self.faces
            .iter()
            .position(|f| sorted(f.map(|c| self.corners[c])) == key)
    }
}

/// One tetrahedron's attributes at face vertices: Q, its slope toward the vertex
/// ∇Q · (x − eye) (∇Q · forward for an orthographic camera; see [`Slope`]), and its volume's
/// mean beam direction r̄ with its sub-volume's reference distance t₀.
#[derive(Default)]
pub(super) struct TetAttrs {
    pub(super) q: Vec<f32>,
    pub(super) slope: Vec<f32>,
    pub(super) beam: Vec<f32>,
}

impl TetAttrs {
    pub(super) fn with_capacity(vertices: usize) -> TetAttrs {
        TetAttrs {
            q: Vec::with_capacity(4 * vertices),
            slope: Vec::with_capacity(4 * vertices),
            beam: Vec::with_capacity(4 * vertices),
        }
    }

    pub(super) fn push(&mut self, q: [f32; 4], slope: [f32; 4], beam: [f32; 4]) {
        self.q.extend(q);
        self.slope.extend(slope);
        self.beam.extend(beam);
    }
}

/// ∇Q · d along a viewing ray from the rasteriser's interpolation. Along the ray x = o + t d
/// through a face point x, ∇Q · d = ∇Q · (x − o) / t, and ∇Q · (x − o) is affine in x, so
/// interpolated from the face's vertices (perspective-correct interpolation is the linear one
/// on the face in 3D) it is exact: one interpolated vec4 instead of a flat 3 × 4 gradient
/// (fewer bytes a vertex and fewer inputs a triangle), and the fragment divides by its t. For
/// an orthographic camera d is the forward axis everywhere and ∇Q · d itself is the attribute.
#[derive(Clone, Copy)]
pub(super) struct Slope {
    pub(super) eye: Vec3,
    pub(super) forward: Option<Vec3>,
}

impl Slope {
    pub(super) fn new(eye: &CameraFrame) -> Slope {
        Slope {
            eye: eye.position,
            forward: eye.orthographic.then_some(eye.forward),
        }
    }

    /// The attribute of gradient `g` (rows x, y, z) at the vertex `x`.
    pub(super) fn at(&self, g: &[[f32; 4]; 3], x: Vec3) -> [f32; 4] {
        let v = self.forward.unwrap_or(x - self.eye);
        std::array::from_fn(|k| g[0][k] * v.x + g[1][k] * v.y + g[2][k] * v.z)
    }
}

/// Face vertex arrays: positions, the attributes of the tetrahedron `a` a face bounds and, for
/// a face between two sub-volumes drawn once ([`tetra_geometry`]), those of the tetrahedron `b`
/// on its other side (empty otherwise), and the triangles.
pub(super) struct Arrays {
    pub(super) slope: Slope,
    pub(super) pos: Vec<f32>,
    pub(super) a: TetAttrs,
    pub(super) b: TetAttrs,
    pub(super) idx: Vec<u32>,
}

impl Arrays {
    pub(super) fn with_capacity(slope: Slope, vertices: usize, indices: usize, pairs: bool) -> Arrays {
        Arrays {
            slope,
            pos: Vec::with_capacity(3 * vertices),
            a: TetAttrs::with_capacity(vertices),
            b: TetAttrs::with_capacity(if pairs { vertices } else { 0 }),
            idx: Vec::with_capacity(indices),
        }
    }

    /// Appends a vertex at `x` with Q `q`, gradient `g`, beam direction and t₀ `beam`; its index.
    pub(super) fn vertex(&mut self, x: Vec3, q: [f32; 4], g: &[[f32; 4]; 3], beam: [f32; 4]) -> u32 {
        let i = (self.pos.len() / 3) as u32;
        self.pos.extend(x.to_array());
        self.a.push(q, self.slope.at(g, x), beam);
        i
    }

    /// Appends tetrahedron B's attributes at the last vertex (at `x`).
    pub(super) fn other(&mut self, x: Vec3, q: [f32; 4], g: &[[f32; 4]; 3], beam: [f32; 4]) {
        self.b.push(q, self.slope.at(g, x), beam);
    }
}

/// A face's vertex indices in ascending order (to find a face two tetrahedra share).
pub(super) fn sorted(mut f: [u32; 3]) -> [u32; 3] {
    f.sort_unstable();
    f
}

/// The reference distance t₀ of a sub-volume's antiderivative F(t) = Q(t)(t − t₀) −
/// (∇Q·d)(t − t₀)²/2 (glsl/underwater/shafts_common.glsl): any t₀ common to a tetrahedron's faces
/// gives the same chord integral F(t_back) − F(t_front), and one near the sub-volume keeps the
/// terms ~Q × its size instead of ~Q × its distance (the per-pixel sum is a difference of
/// them: float cancellation ε Q t² |∇Q| / |∫Q|). The distance from the eye to the mean of the
/// sub-volume's tetrahedron corners; 0 where a corner lies in front of the near plane (or
/// behind the eye), where clipping removes front faces and the back faces alone must give
/// ∫₀^{t_back}, F(0) = 0.
pub(super) fn reference_distance(
    prism: &[[u32; 4]],
    eye: &CameraFrame,
    view_projection: Mat4,
    p: &impl Fn(u32) -> Vec3,
) -> f32 {
    let corners = prism.iter().flatten().map(|&v| p(v));
    let mut sum = Vec3::ZERO;
    let mut count = 0.0;
    for c in corners {
        let h = view_projection * c.extend(1.0);
        if h.z < -h.w {
            return 0.0;
        }
        sum += c;
        count += 1.0;
    }
    let centre = sum / count;
    if eye.orthographic {
        (centre - eye.position).dot(eye.forward)
    } else {
        (centre - eye.position).length()
    }
}

/// The tetrahedron with GL vertex indices `tet` when it can add to a pixel: its Q, ∇Q and
/// outward faces ([`tetra_geometry`]).
pub(super) fn tet_of(
    tet: &[u32; 4],
    radiance: &[[f32; 4]],
    factor: f32,
    view_projection: Mat4,
    p: &impl Fn(u32) -> Vec3,
) -> Option<Tet> {
    if !drawable(tet, radiance, factor, view_projection, p) {
        return None;
    }
    // Q × the sub-volume's flux-conserving factor (flux_conserving_factor).
    let rad = tet.map(|v| radiance[v as usize].map(|q| q * factor));
    let x = tet.map(p);
    let (e1, e2, e3) = (x[1] - x[0], x[2] - x[0], x[3] - x[0]);
    // Rows e_i: M g = ΔL, g = M⁻¹ ΔL.
    let inv = Mat3::from_cols(e1, e2, e3).transpose().inverse();
    let mut g = [[0.0f32; 4]; 3];
    for k in 0..4 {
        let dl = Vec3::new(rad[1][k] - rad[0][k], rad[2][k] - rad[0][k], rad[3][k] - rad[0][k]);
        let gk = inv * dl;
        for (axis, row) in g.iter_mut().enumerate() {
            row[k] = gk[axis];
        }
    }
    // Each face (i, j, k) wound so that its normal points away from the opposite vertex m.
    let faces = [[0, 1, 2, 3], [0, 1, 3, 2], [0, 2, 3, 1], [1, 2, 3, 0]].map(|[i, j, k, m]| {
        let nrm = (x[j] - x[i]).cross(x[k] - x[i]);
        if nrm.dot(x[m] - x[i]) > 0.0 {
            [i, k, j]
        } else {
            [i, j, k]
        }
    });
    Some(Tet {
        corners: *tet,
        q: rad,
        g,
        faces,
    })
}

/// Whether the tetrahedron with GL vertex indices `tet` can add to a pixel ([`tet_of`] gives
/// it then): lit, not wholly outside one clip plane, not degenerate.
pub(super) fn drawable(
    tet: &[u32; 4],
    radiance: &[[f32; 4]],
    factor: f32,
    view_projection: Mat4,
    p: &impl Fn(u32) -> Vec3,
) -> bool {
    if tet
        .iter()
        .all(|&v| radiance[v as usize].iter().all(|&q| q * factor == 0.0))
    {
        return false; // unlit (or wholly shadowed): contributes nothing
    }
    let x = tet.map(p);
    let clip = x.map(|c| view_projection * c.extend(1.0));
    if (0..3).any(|a| clip.iter().all(|c| c[a] > c.w) || clip.iter().all(|c| c[a] < -c.w)) {
        return false; // wholly outside one clip plane: no fragment
    }
    let (e1, e2, e3) = (x[1] - x[0], x[2] - x[0], x[3] - x[0]);
    let det = e1.dot(e2.cross(e3));
    let scale = e1.length() * e2.length() * e3.length();
    !(det.is_nan() || det.abs() <= 1e-9 * scale) // else degenerate: zero volume, zero contribution
}

/// Appends the four vertices of `tet` (beam direction and t₀ `beam`); the first one's index.
pub(super) fn vertices(tet: &Tet, out: &mut Arrays, beam: [f32; 4], p: &impl Fn(u32) -> Vec3) -> u32 {
    let first = out.vertex(p(tet.corners[0]), tet.q[0], &tet.g, beam);
    for c in 1..4 {
        out.vertex(p(tet.corners[c]), tet.q[c], &tet.g, beam);
    }
    first
}
