//! Illumination volumes (§4.1, §4.2, §5.1), tier: closed forms (CPU only). The volumes against
//! closed forms and against light tracing (`reference::light_trace`), the vertex and index
//! arrays handed to GL, and the build time.
use glam::{Vec2, Vec3};
use std::time::Instant;
use waterlight::illumination::{IlluminationVolumes, BAND_GROUP};
use waterlight::optics::interface::fresnel_reflectance;
use waterlight::reference::light_trace::{caustics_on_plane, trace_refracted, RayGrid};
use waterlight::surface::{HeightField, SurfaceMesh, Wave};

const E: [f32; 3] = [1.0, 0.9, 0.7];
const N: [f32; 3] = [1.331, 1.334, 1.338];
const C: [f32; 3] = [0.03, 0.06, 0.4];
const N_GEOM: f32 = 1.334;

fn sun(zenith_deg: f32, azimuth_deg: f32) -> Vec3 {
    let (t, p) = (zenith_deg.to_radians(), azimuth_deg.to_radians());
    Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

fn mean(v: &[f32]) -> f32 {
    v.iter().sum::<f32>() / v.len() as f32
}

/// √(mean (a − b)²) / mean b: the RMSE relative to the mean (not to the RMS of `b`, as
/// `output::diff` and the other tests' `rel_rmse`), for caustic maps whose cells are compared
/// with the mean irradiance.
fn relative_rmse(a: &[f32], b: &[f32]) -> f32 {
    let se: f32 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (se / a.len() as f32).sqrt() / mean(b)
}

#[test]
fn flat_water_volumes_and_light_tracing_match_the_closed_form() {
    let s = sun(40.0, 120.0);
    let mesh = SurfaceMesh::build(&HeightField::Flat, 0.0, Vec2::splat(-4.0), Vec2::splat(4.0), 16, 16).unwrap();
    let depth = 3.0;
    let vols = IlluminationVolumes::build(&mesh, s, &E, N_GEOM, &N, &C, &[1.0, depth]);
    let (lo, hi) = (Vec2::splat(-1.5), Vec2::splat(1.5));
    let traced = caustics_on_plane(&mesh, s, &E, N_GEOM, &N, &C, depth, lo, hi, 24, 24, 64, 7);
    let cos_t = (1.0 - (1.0 - s.z * s.z) / (N_GEOM * N_GEOM)).sqrt(); // cos θ′, Snell
    for b in 0..3 {
        // E_h = E cos θ_s T(θ_s) exp(−c z / cos θ′).
        let want = E[b] * s.z * (1.0 - fresnel_reflectance(s.z, 1.0, N[b])) * (-C[b] * depth / cos_t).exp();
        let grid = vols.irradiance_on_plane(depth, b, lo, hi, 24, 24);
        assert!(grid.iter().all(|g| (g - want).abs() < 1e-4 * want), "band {b}");
        let m = mean(&traced[b]);
        let worst = traced[b].iter().map(|t| (t / want - 1.0).abs()).fold(0.0, f32::max);
        println!("flat band {b}: closed form {want:.5}, traced mean {m:.5}, worst cell {worst:.4}");
        assert!((m / want - 1.0).abs() < 2e-3, "band {b}: traced mean {m} vs {want}");
        assert!(worst < 0.1, "band {b}: worst traced cell off by {worst}");
    }
}

#[test]
fn traced_rays_carry_the_transmitted_flux() {
    let s = sun(30.0, 0.0);
    let mesh = SurfaceMesh::build(&HeightField::Flat, 0.0, Vec2::ZERO, Vec2::splat(2.0), 4, 4).unwrap();
    let rays = RayGrid::over_mesh(&mesh, 1e4, 1);
    let (mut flux, mut count) = (0.0f64, 0usize);
    trace_refracted(
        &mesh,
        s,
        N_GEOM,
        &N,
        &rays,
        |o, d, t| {
            assert!(d.z < 0.0 && (d.length() - 1.0).abs() < 1e-5 && o.z.abs() < 1e-5);
            flux += (rays.ray_flux(s, E[0]) * t[0]) as f64;
            count += 1;
        },
        None,
    );
    let want = E[0] * s.z * (1.0 - fresnel_reflectance(s.z, 1.0, N[0])) * 4.0;
    assert_eq!(count, rays.nx * rays.ny);
    assert!((flux as f32 / want - 1.0).abs() < 1e-4, "{flux} vs {want}");
}

/// A single sine wave along x, A = 0.1 m, λ = 2 m: the first focus is near
/// 1 / (A k² (1 − 1/n)) ≈ 4 m, so 2 m is halfway to it.
fn sine_mesh(cells_x: usize) -> SurfaceMesh {
    let wave = Wave {
        amplitude: 0.1,
        wavelength: 2.0,
        direction: 0.0,
        phase: 0.3,
    };
    let (lo, hi) = (Vec2::new(-4.0, -3.0), Vec2::new(8.0, 3.0));
    SurfaceMesh::build(&HeightField::Waves(vec![wave]), 0.0, lo, hi, cells_x, cells_x / 4).unwrap()
}

#[test]
fn sine_wave_caustics_match_light_tracing_before_the_focus() {
    let s = sun(20.0, 30.0);
    let depth = 2.0;
    let (lo, hi, nx, ny) = (Vec2::new(0.0, -1.0), Vec2::new(4.0, 1.0), 64, 16);
    let planes = [0.5, 1.0, depth];
    let mut errors = Vec::new();
    for cells in [128, 256] {
        let mesh = sine_mesh(cells);
        let vols = IlluminationVolumes::build(&mesh, s, &E, N_GEOM, &N, &C, &planes);
        assert!(
            (0..vols.volume_count()).all(|t| !vols.is_clamped(t, 3)),
            "before the focus"
        );
        let traced = caustics_on_plane(&mesh, s, &E, N_GEOM, &N, &C, depth, lo, hi, nx, ny, 256, 11);
        for (b, tr) in traced.iter().enumerate() {
            let vol = vols.irradiance_on_plane(depth, b, lo, hi, nx, ny);
            let rmse = relative_rmse(&vol, tr);
            let (cv, ct) = (
                vol.iter().cloned().fold(0.0, f32::max) / mean(&vol),
                tr.iter().cloned().fold(0.0, f32::max) / mean(tr),
            );
            println!("sine {cells} cells, band {b}: relative RMSE {rmse:.4}, max/mean volumes {cv:.3} traced {ct:.3}");
            assert!(rmse < 0.05, "band {b}: RMSE {rmse}");
            assert!(cv > 1.3 && ct > 1.3, "caustic contrast {cv} {ct}");
            errors.push(rmse);
        }
        if cells == 256 {
            // The light tracer's own noise: two seeds differ by √2 × its RMSE.
            let again = caustics_on_plane(&mesh, s, &E, N_GEOM, &N, &C, depth, lo, hi, nx, ny, 256, 12);
            let noise = relative_rmse(&again[0], &traced[0]) / 2f32.sqrt();
            println!("light-tracing noise (256 rays per cell): relative RMSE {noise:.4}");
            assert!(noise < 0.02);
        }
    }
    // The volumes converge with the mesh: halving the cells lowers the error.
    assert!(
        errors[3..].iter().zip(&errors[..3]).all(|(fine, coarse)| fine < coarse),
        "{errors:?}"
    );
}

#[test]
fn gl_buffers_are_consistent_with_the_sub_volumes() {
    let wave = Wave {
        amplitude: 0.1,
        wavelength: 1.5,
        direction: 0.7,
        phase: 0.0,
    };
    let mesh = SurfaceMesh::build(&HeightField::Waves(vec![wave]), 0.0, Vec2::ZERO, Vec2::splat(3.0), 6, 5).unwrap();
    let e5 = [1.0, 0.9, 0.8, 0.7, 0.6];
    let n5 = [1.33; 5];
    let c5 = [0.1, 0.2, 0.3, 0.4, 0.5];
    let planes = [0.5, 1.5, 3.0, 6.0];
    let vols = IlluminationVolumes::build(&mesh, sun(25.0, 200.0), &e5, N_GEOM, &n5, &c5, &planes);
    let buf = vols.slab_vertices();
    assert_eq!(buf.count, vols.slab_vertex_count());
    assert_eq!(buf.band_groups, 2);
    assert_eq!(buf.positions.len(), 3 * buf.count);
    assert_eq!(buf.e_h.len(), 2 * BAND_GROUP * buf.count);
    let faces = vols.slab_faces();
    let tets = vols.tetrahedra();
    assert_eq!(faces.len(), 3 * vols.face_count());
    assert!(faces
        .iter()
        .chain(tets.iter().flatten())
        .all(|&i| (i as usize) < buf.count));
    for t in 0..vols.volume_count() {
        for s in 0..planes.len() {
            let sv = vols.sub_volume(t, s);
            let slab = t * planes.len() + s;
            // The slab's faces use exactly its 6 vertices, whose attributes are the sub-volume's.
            let mut used: Vec<u32> = faces[24 * slab..24 * slab + 24].to_vec();
            used.sort();
            used.dedup();
            assert_eq!(used.len(), 6);
            for (corner, &i) in used.iter().enumerate() {
                let i = i as usize;
                assert_eq!(Vec3::from_slice(&buf.positions[3 * i..]), sv.positions[corner]);
                for b in 0..8 {
                    let (h, p) = (buf.e_h[8 * i + b], buf.e_perp[8 * i + b]);
                    let want = if b < 5 {
                        (sv.e_h[5 * corner + b], sv.e_perp[5 * corner + b])
                    } else {
                        (0.0, 0.0)
                    };
                    assert_eq!((h, p), want);
                }
            }
            assert!(sv.mean_dir.z < 0.0 && (sv.mean_dir.length() - 1.0).abs() < 1e-5);
        }
    }
}

#[test]
fn build_time_of_a_128_squared_mesh_with_32_planes() {
    let waves = vec![
        Wave {
            amplitude: 0.15,
            wavelength: 4.0,
            direction: 0.4,
            phase: 0.0,
        },
        Wave {
            amplitude: 0.05,
            wavelength: 1.7,
            direction: 1.9,
            phase: 2.0,
        },
    ];
    let mesh = SurfaceMesh::build(
        &HeightField::Waves(waves),
        0.0,
        Vec2::splat(-8.0),
        Vec2::splat(8.0),
        128,
        128,
    )
    .unwrap();
    let planes: Vec<f32> = (1..=32).map(|i| 0.5 * i as f32).collect();
    let t0 = Instant::now();
    let vols = IlluminationVolumes::build(&mesh, sun(30.0, 45.0), &E, N_GEOM, &N, &C, &planes);
    let build = t0.elapsed();
    let t1 = Instant::now();
    let buf = vols.slab_vertices();
    let faces = vols.slab_faces();
    let tets = vols.tetrahedra();
    let buffers = t1.elapsed();
    println!(
        "128² mesh, 32 planes: build {:.1} ms, buffers {:.1} ms ({} volumes, {} slabs, {} vertices, {} faces, {} tets)",
        build.as_secs_f64() * 1e3,
        buffers.as_secs_f64() * 1e3,
        vols.volume_count(),
        vols.slab_count(),
        buf.count,
        faces.len() / 3,
        tets.len()
    );
    assert_eq!(vols.slab_count(), 2 * 128 * 128 * 32);
    assert!(build.as_secs_f64() < 10.0);
}
