//! §3 sea colour on the GPU, tier: a property of the image. The image reads the integrated
//! scattering map, which holds one value every `sea_colour.map_stride` surface grid vertices,
//! at every pixel; a read whose slope jumps on the map's grid lines shows them as straight
//! seams (figure 3(a): streaks and rectangular blocks, issue #18). The mesh's own grid lines
//! kink the image too (the interpolated normals, as in the CPU reference), every mesh line
//! alike. The bilinear read (the thesis's per-vertex values as hardware interpolates them, the
//! thesis method's) kinks the light scattered in the water on the map's lines several times as
//! much as on the mesh lines between them; the Catmull-Rom read ([`MapReading::CatmullRom`], the
//! corrected method's) no more. Both read the corrected method's maps.
mod common;

use glam::Vec3;
use waterlight::gl::BackendChoice;
use waterlight::scene::{Method, Scene};
use waterlight::sea_colour::{MapReading, Scattering, SeaColour};
use waterlight::surface::SurfaceMesh;
use waterlight::Section;

/// Luminance of linear sRGB.
fn luminance(p: [f32; 3]) -> f64 {
    f64::from(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])
}

/// Mean |second difference| of `values` at the samples whose span (half-way to each neighbour)
/// a line of `coords` crosses, split by the kind of line: (on a map line, on a mesh line
/// between them). `coords` are map grid coordinates (a mesh line every 1/stride of them).
fn kinks_on_lines(values: &[f64], coords: &[f64], stride: f64, sums: &mut [(f64, usize); 2]) {
    for c in 1..values.len() - 1 {
        let d2 = (values[c - 1] - 2.0 * values[c] + values[c + 1]).abs();
        let (a, b) = (0.5 * (coords[c - 1] + coords[c]), 0.5 * (coords[c] + coords[c + 1]));
        let mesh_line = |x: f64| (x * stride).floor();
        if mesh_line(a) == mesh_line(b) {
            continue;
        }
        let kind = if a.floor() != b.floor() { 0 } else { 1 };
        sums[kind].0 += d2;
        sums[kind].1 += 1;
    }
}

/// For fig3a in the corrected method at `w` × `h` with the map read as `reading` says, over the region x 150–470,
/// y 250–480 of 640 × 480 (the lower half, where the seams showed): the mean |second
/// difference| of the light scattered in the water (image minus the image without scattering)
/// on the map's grid lines over that on the mesh lines between them, along rows (lines of
/// constant x) and along columns (constant y).
fn seam_ratios(w: usize, h: usize, reading: MapReading) -> [f64; 2] {
    let mut s = Scene::load("fig3a").unwrap();
    s.set_size(w, h).unwrap();
    let ctx = common::ctx_on(BackendChoice::Auto);
    // Each method's own reading: the thesis's bilinear, the corrected method's Catmull-Rom.
    assert_eq!(SeaColour::new(&ctx, &s).unwrap().map_reading(), MapReading::Bilinear);
    s.method = Method::Corrected;
    let mut p = SeaColour::new(&ctx, &s).unwrap();
    assert_eq!(p.map_reading(), MapReading::CatmullRom);
    p.set_map_reading(&ctx, reading).unwrap();
    // A new scene keeps the reading.
    p.set_scene(&ctx, &s).unwrap();
    assert_eq!(p.map_reading(), reading);
    let full = p.render(&ctx, Scattering::Double, None).unwrap().image;
    let none = p.render(&ctx, Scattering::None, None).unwrap().image;
    let scattered: Vec<f64> = full
        .pixels
        .iter()
        .zip(&none.pixels)
        .map(|(&a, &b)| luminance(a) - luminance(b))
        .collect();
    // Where each pixel's ray meets the surface mesh, in map grid coordinates.
    let sf = &s.surface;
    let mesh = SurfaceMesh::build(&sf.field, sf.time, sf.min, sf.max, sf.cells[0], sf.cells[1]).unwrap();
    let stride = s.sea_colour.map_stride;
    let map_cells = [sf.cells[0] / stride, sf.cells[1] / stride].map(|c| c as f64);
    let coords: Vec<[f64; 2]> = (0..w * h)
        .map(|i| {
            let (o, d) = s.camera.ray((i % w) as f32, (i / w) as f32, w, h);
            let q = mesh.intersect(o, d, 0.0).map_or(Vec3::ZERO, |hit| hit.position);
            [
                f64::from((q.x - sf.min.x) / (sf.max.x - sf.min.x)) * map_cells[0],
                f64::from((q.y - sf.min.y) / (sf.max.y - sf.min.y)) * map_cells[1],
            ]
        })
        .collect();
    let (x0, x1) = (150 * w / 640, 470 * w / 640);
    let (y0, y1) = (250 * h / 480, 480 * h / 480);
    let mut ratios = [0.0; 2];
    for (axis, ratio) in ratios.iter_mut().enumerate() {
        let mut sums = [(0.0, 0usize); 2];
        let lines: Vec<Vec<usize>> = if axis == 0 {
            (y0..y1).map(|y| (x0..x1).map(|x| y * w + x).collect()).collect()
        } else {
            (x0..x1).map(|x| (y0..y1).map(|y| y * w + x).collect()).collect()
        };
        for line in lines {
            let values: Vec<f64> = line.iter().map(|&i| scattered[i]).collect();
            let along: Vec<f64> = line.iter().map(|&i| coords[i][axis]).collect();
            kinks_on_lines(&values, &along, stride as f64, &mut sums);
        }
        assert!(
            sums.iter().all(|&(_, n)| n > 100),
            "fig3a {w}×{h}: too few pixels on the grid lines ({sums:?})"
        );
        *ratio = (sums[0].0 / sums[0].1 as f64) / (sums[1].0 / sums[1].1 as f64);
    }
    ratios
}

/// fig3a at 320 × 240: read bilinearly, the scattered light kinks on the map's grid lines
/// more than 3× as much as on the mesh lines between them along rows (the seams the metric
/// must see); read by Catmull-Rom, no more than 1.5× along rows and along columns.
#[test]
fn the_catmull_rom_read_leaves_no_seams_in_fig3a() {
    let bilinear = seam_ratios(320, 240, MapReading::Bilinear);
    let smooth = seam_ratios(320, 240, MapReading::CatmullRom);
    eprintln!(
        "fig3a 320×240: kinks on the map's lines / on the mesh's lines between (rows, columns): bilinear {bilinear:.2?}, Catmull-Rom {smooth:.2?}"
    );
    assert!(
        bilinear[0] > 3.0,
        "the bilinear read's seams unseen: kinks {bilinear:.2?} × those on the mesh lines between them"
    );
    assert!(
        smooth.iter().all(|&r| r < 1.5),
        "seams on the scattering map's grid lines with the Catmull-Rom read: kinks {smooth:.2?} × those on the mesh lines between them"
    );
}
