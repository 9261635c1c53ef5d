//! The foundation's surface view, tier: animation. `set_scene` to another time, sun or image
//! size renders as a fresh pipeline without linking.
mod common;

use waterlight::above_water::AboveWater;
use waterlight::gl::BackendChoice;
use waterlight::kit::Section;
use waterlight::scene::Scene;

/// `Section::set_scene` keeps the compiled program and leaves the image a fresh pipeline on the
/// new scene draws, bit for bit: the `surface` preset at 64×48, then another surface time,
/// another sun and another image size.
#[test]
fn set_scene_keeps_the_program_and_matches_a_new_pipeline() {
    let ctx = common::ctx_on(BackendChoice::Auto);
    let mut scene = Scene::load("surface").unwrap();
    scene.set_size(64, 48).unwrap();
    let mut p = AboveWater::new(&ctx, &scene).unwrap();
    let mut last = p.render(&ctx).unwrap().spectral;
    let mut later = scene.clone();
    later.surface.time += 0.5;
    let mut sun = later.clone();
    sun.sun.zenith = 50f32.to_radians();
    let mut resized = sun.clone();
    resized.set_size(48, 40).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (what, next) in [("surface.time", later), ("sun", sun), ("image size", resized)] {
        let linked = ctx.programs_linked();
        p.set_scene(&ctx, &next).unwrap();
        let kept = p.render(&ctx).unwrap().spectral;
        assert_eq!(ctx.programs_linked(), linked, "{what}: set_scene linked programs");
        let fresh = AboveWater::new(&ctx, &next).unwrap().render(&ctx).unwrap().spectral;
        assert!(
            bits(&kept) == bits(&fresh),
            "{what}: the image differs from a new pipeline's"
        );
        assert!(bits(&kept) != bits(&last), "{what}: the new scene changed nothing");
        last = kept;
    }
}
