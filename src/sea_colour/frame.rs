//! The §3 pipeline per frame: the sample points (step 1) and the passes of steps 2–5.
use std::path::Path;

use super::model::Bathymetry;
use super::pipeline::{rgba, Group, Scattering, SeaColour, CELL_VSF_GRID};
use super::tables::{VSF_ENTRIES, V_RADIUS};
use crate::gl::*;
use crate::kit::{GroupSink, RenderOptions, Rendered, Section, Timer};
use crate::optics::interface::refract;

impl SeaColour {
    /// Per-vertex sample data (step 1): vertex + floor distance, refracted direction + valid.
    fn sample_textures(&self, ctx: &Context) -> Result<(Texture2d, Texture2d), GlError> {
        let cam = &self.scene.camera;
        let f = cam.frame(self.scene.image.width as f32 / self.scene.image.height as f32);
        let (w, h) = (self.grid[0], self.grid[1]);
        let stride = self.scene.sea_colour.map_stride;
        let (mut origin, mut dir) = (vec![0f32; w * h * 4], vec![0f32; w * h * 4]);
        for i in 0..w * h {
            let vi = self.mesh.vertex_index((i % w) * stride, (i / w) * stride);
            let (v, nrm) = (&self.mesh.positions[vi], &self.mesh.normals[vi]);
            let d = if f.orthographic {
                f.forward
            } else {
                (*v - f.position).normalize()
            };
            let n = if d.dot(*nrm) > 0.0 { -*nrm } else { *nrm };
            let t = refract(d, n, 1.0 / self.n_path).filter(|t| t.z < -1e-6);
            let floor = t.and_then(|t| self.bathy.ray_distance(*v, t)).unwrap_or(1e30);
            origin[i * 4..i * 4 + 4].copy_from_slice(&[v.x, v.y, v.z, floor]);
            if let Some(t) = t {
                dir[i * 4..i * 4 + 4].copy_from_slice(&[t.x, t.y, t.z, 1.0]);
            }
        }
        Ok((rgba(ctx, w, h, false, &origin)?, rgba(ctx, w, h, false, &dir)?))
    }

    /// Renders the image; `dump` writes every map of the first band group as EXR into a folder.
    pub fn render(&self, ctx: &Context, scattering: Scattering, dump: Option<&Path>) -> Result<Rendered, crate::Error> {
        let opts = RenderOptions {
            scattering,
            dump_maps: dump.map(Path::to_path_buf),
        };
        Section::render(self, ctx, &opts)
    }

    /// Draws the frame, handing each band group's radiance to `sink` ([`Section::draw`]);
    /// `dump` writes every map of the first band group as EXR into a folder.
    pub fn draw(
        &self,
        ctx: &Context,
        (scattering, dump): (Scattering, Option<&Path>),
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        let sc = &self.scene;
        let p = &sc.sea_colour;
        let (origin_tex, dir_tex) =
            timer.time(ctx, "sample points (CPU, surface grid)", || self.sample_textures(ctx))?;
        let nd = self.dirs.len();
        let tiles = [self.tiles[0] as i32, self.tiles[1] as i32];
        let grid = [self.grid[0] as i32, self.grid[1] as i32];
        for (gi, g) in self.groups.iter().enumerate() {
            let base = |per_tile: i32| {
                vec![
                    ("tiles", Uniform::IVec2(tiles)),
                    ("grid", Uniform::IVec2(grid)),
                    ("per_tile", Uniform::Int(per_tile)),
                    ("sample_origin", Uniform::Texture(&origin_tex)),
                    ("sample_dir", Uniform::Texture(&dir_tex)),
                    ("plane_spacing", Uniform::Float(self.spacing)),
                    ("vsf_table", Uniform::Texture(&g.vsf)),
                    ("vsf_size", Uniform::Vec4([VSF_ENTRIES as f32, 0.0, 0.0, 0.0])),
                ]
            };
            let need_single = scattering.weights()[0] > 0.0 || dump.is_some();
            let need_double = scattering.weights()[1] > 0.0 || dump.is_some();
            if need_single {
                timer.time(ctx, "single-scattering maps", || {
                    let mut u = base(1);
                    u.extend([
                        ("beams", Uniform::Texture(&g.beams)),
                        ("beam_count", Uniform::Int(self.beams.len() as i32)),
                        ("attenuation", Uniform::Vec4(g.c)),
                    ]);
                    let mut pass = Pass::begin(
                        ctx,
                        PassDesc {
                            name: "single-scattering maps",
                            thesis: "§3: single scattering of sun and sky at the sample points of every sample plane",
                            target: &self.single_atlas,
                            clear: Clear::ALL,
                            state: RenderState::OVERWRITE,
                        },
                    )?;
                    pass.draw_raw(&self.single_prog, &self.corner, &u, p.planes)?;
                    pass.end()
                })?;
            }
            let second = |target: &FloatTarget,
                          by_dir: bool,
                          plane: usize,
                          mode: i32,
                          clear: bool|
             -> Result<(), GlError> {
                let mut u = base(if by_dir { 1 } else { nd as i32 });
                u.retain(|(n, _)| !n.starts_with("vsf_") && *n != "plane_spacing");
                u.extend(self.second_uniforms(g, by_dir, plane, mode));
                let mut pass = Pass::begin(ctx, PassDesc {
                    name: "scattering maps: luminance map × VSF map, accumulated",
                    thesis: "§3.1 Eq. (1): for each of n_d directions, L1(z_k, θ_m, φ_m) ΔΩ · β(α′) added into the accumulation buffer",
                    target,
                    clear: if clear { Clear::ALL } else { Clear::NONE },
                    state: RenderState { blend: Some(Blend::ADD), ..RenderState::OVERWRITE },
                })?;
                pass.draw_raw(
                    &self.second_prog,
                    &self.corner,
                    &u,
                    if by_dir { nd } else { p.planes * nd },
                )?;
                pass.end()
            };
            if need_double {
                timer.time(ctx, "scattering maps (Eq. 1 accumulation)", || {
                    second(&self.double_atlas, false, 0, 0, true)
                })?;
                timer.time(ctx, "forward peak of the second scattering", || {
                    let mut u = base(1);
                    u.extend([
                        ("beams", Uniform::Texture(&g.beams)),
                        ("beam_count", Uniform::Int(self.beams.len() as i32)),
                        ("attenuation", Uniform::Vec4(g.c)),
                        ("peak_b", Uniform::Vec4(g.peak_b)),
                    ]);
                    u.extend(self.floor_uniforms());
                    let mut pass = Pass::begin(ctx, PassDesc {
                        name: "forward peak of the second scattering",
                        thesis: "§3.1 Eq. (1): the part of the integral within 12° of the way to the eye, where β peaks, added (ONE, ONE)",
                        target: &self.double_atlas,
                        clear: Clear::NONE,
                        state: RenderState { blend: Some(Blend::ADD), ..RenderState::OVERWRITE },
                    })?;
                    pass.draw_raw(&self.peak_prog, &self.corner, &u, p.planes)?;
                    pass.end()
                })?;
            }
            timer.time(ctx, "attenuation maps", || {
                let mut u = base(1);
                u.retain(|(n, _)| !n.starts_with("vsf_"));
                u.extend([
                    ("plane_count", Uniform::Int(p.planes as i32)),
                    ("attenuation", Uniform::Vec4(g.c)),
                    ("source_decay", Uniform::Float(self.beams.iter().find(|b| b.is_sun).map_or(0.0, |b| 1.0 / b.mu))),
                ]);
                let mut pass = Pass::begin(ctx, PassDesc {
                    name: "attenuation maps",
                    thesis: "§3.1: G(z_k) = exp(−c z_k sec θ_ji), integrated over the view-ray slab of each sample plane",
                    target: &self.atten_atlas,
                    clear: Clear::ALL,
                    state: RenderState::OVERWRITE,
                })?;
                pass.draw_raw(&self.atten_prog, &self.corner, &u, p.planes)?;
                pass.end()
            })?;
            if let Some(d) = dump.filter(|_| gi == 0) {
                self.dump_maps(ctx, d, "before", &second)?;
            }
            timer.time(ctx, "× attenuation maps (blending)", || {
                let thesis =
                    "§3.1: the accumulated maps multiplied by the attenuation map with blending (DST_COLOR, ZERO)";
                if need_single {
                    self.accum
                        .multiply(ctx, &self.single_atlas, self.atten_atlas.color(), [1.0; 4], thesis)?;
                }
                if need_double {
                    self.accum
                        .multiply(ctx, &self.double_atlas, self.atten_atlas.color(), [1.0; 4], thesis)?;
                }
                Ok(())
            })?;
            if let Some(d) = dump.filter(|_| gi == 0) {
                self.dump_maps(ctx, d, "after", &second)?;
            }
            timer.time(ctx, "integrate maps along the view ray", || {
                self.integrate(ctx, scattering)
            })?;
            timer.time(ctx, "image: surface, reflection, scattering, floor", || {
                self.image_passes(ctx, g)
            })?;
            sink.take(ctx, timer, gi, &self.image)?;
        }
        Ok(())
    }

    pub(super) fn second_uniforms<'a>(
        &'a self,
        g: &'a Group,
        by_dir: bool,
        plane: usize,
        mode: i32,
    ) -> Vec<(&'static str, Uniform<'a>)> {
        let p = &self.scene.sea_colour;
        let f = &self.floor;
        vec![
            ("tile_by_direction", Uniform::Int(by_dir as i32)),
            ("plane_spacing", Uniform::Float(self.spacing)),
            ("fixed_plane", Uniform::Int(plane as i32)),
            ("mode", Uniform::Int(mode)),
            ("directions", Uniform::Vec4Array(&self.directions_uniform)),
            (
                "flat_floor",
                Uniform::Vec2(match self.bathy {
                    Bathymetry::Infinite => [1.0, 1e30],
                    Bathymetry::Constant(d) => [1.0, d],
                    Bathymetry::Slope { .. } | Bathymetry::Grid(_) => [0.0, 0.0],
                }),
            ),
            ("cell_vsf", Uniform::Texture(&g.cell_vsf)),
            ("cell_vsf_size", Uniform::Vec2([CELL_VSF_GRID as f32, V_RADIUS])),
            ("l1_table", Uniform::Texture(&g.l1)),
            (
                "l1_size",
                Uniform::Vec4([
                    p.table_lengths as f32,
                    (p.planes * self.dirs.len()) as f32,
                    self.l1_scale,
                    self.dirs.len() as f32,
                ]),
            ),
            ("floor_table", Uniform::Texture(&self.floor_tex)),
            ("floor_grid", Uniform::Vec4([f.g as f32, f.min.x, f.min.y, 0.0])),
            ("floor_extent", Uniform::Vec4([f.max.x, f.max.y, 0.0, 0.0])),
        ]
    }
}

impl Section for SeaColour {
    fn check_scene(scene: &crate::scene::Scene) -> Result<(), crate::Error> {
        super::check_scene(scene)
    }
    fn new(ctx: &Context, scene: &crate::scene::Scene) -> Result<SeaColour, crate::Error> {
        SeaColour::new(ctx, scene)
    }
    fn scene(&self) -> &crate::scene::Scene {
        SeaColour::scene(self)
    }
    fn set_scene(&mut self, ctx: &Context, scene: &crate::scene::Scene) -> Result<(), crate::Error> {
        *self = SeaColour::new(ctx, scene)?;
        Ok(())
    }
    fn draw(
        &self,
        ctx: &Context,
        opts: &RenderOptions,
        timer: &mut Timer,
        sink: &mut dyn GroupSink,
    ) -> Result<(), crate::Error> {
        SeaColour::draw(self, ctx, (opts.scattering, opts.dump_maps.as_deref()), timer, sink)
    }
}
