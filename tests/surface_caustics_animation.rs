//! §5 seen from above, tier: animation. fig12a's drop: each frame a function of its number
//! alone, and `set_scene` from frame to frame rendering as a fresh pipeline without linking.
mod common;

use waterlight::scene::Scene;
use waterlight::surface_caustics::animate::Animation;
use waterlight::surface_caustics::SurfaceCaustics;

/// fig12a at 64 × 48 and its animation.
fn fig12a() -> (Scene, Animation) {
    let mut scene = Scene::load("fig12a").expect("preset");
    scene.set_size(64, 48).expect("size");
    let a = Animation::new(&scene).expect("animation");
    (scene, a)
}

/// Frame k of the drop is the same whichever frames were computed before (what `--shard`
/// relies on), the ripples spread, and the teapot falls into the water.
#[test]
fn animation_frames_are_deterministic() {
    let (scene, mut a) = fig12a();
    let direct = a.scene_at(40).expect("frame");
    let mut b = Animation::new(&scene).expect("animation");
    for k in [0, 5, 60, 13] {
        b.scene_at(k).expect("frame");
    }
    let again = b.scene_at(40).expect("frame");
    let h = |s: &Scene| match &s.surface.field {
        waterlight::surface::HeightField::Ripples(f) => f.heights.clone(),
        _ => panic!("ripples expected"),
    };
    assert_eq!(h(&direct), h(&again), "bit-identical heights");
    assert_eq!(direct.objects[0].position, again.objects[0].position);
    assert!(h(&direct).iter().any(|&x| x.abs() > 1e-4), "ripples after the drop");
    let start = a.scene_at(0).expect("frame");
    assert!(start.objects[0].position.z > 0.0 && direct.objects[0].position.z < -0.3);
    let ctx = common::ctx();
    let mut p = SurfaceCaustics::new(&ctx, &direct).expect("pipeline");
    let one = p.render(&ctx).expect("render").spectral;
    p.set_scene(&ctx, &start).expect("frame 0");
    p.render(&ctx).expect("render");
    p.set_scene(&ctx, &again).expect("frame 40");
    assert_eq!(
        p.render(&ctx).expect("render").spectral,
        one,
        "same image after other frames"
    );
}

/// `set_scene` keeps the compiled programs and leaves nothing of the frame before: fig12a at
/// 64 × 48, rendered while the teapot falls (frame 10, above the water), then given a later
/// frame (40, under it) and then that frame with the sun moved, renders each byte for byte as
/// a pipeline built for it does, and links no program.
#[test]
fn set_scene_keeps_the_programs_and_renders_as_a_fresh_pipeline() {
    let (_, mut a) = fig12a();
    let falling = a.scene_at(10).expect("frame");
    let later = a.scene_at(40).expect("frame");
    let mut sun_moved = later.clone();
    sun_moved.sun.zenith = 50f32.to_radians();
    let ctx = common::ctx();
    let bits = |s: &[f32]| s.iter().map(|v| v.to_bits()).collect::<Vec<u32>>();
    let mut p = SurfaceCaustics::new(&ctx, &falling).expect("pipeline");
    let mut before = bits(&p.render(&ctx).expect("render").spectral);
    for next in [&later, &sun_moved] {
        let linked = ctx.programs_linked();
        p.set_scene(&ctx, next).expect("set_scene");
        let moved = bits(&p.render(&ctx).expect("render").spectral);
        assert_eq!(ctx.programs_linked(), linked, "set_scene linked programs");
        let fresh = SurfaceCaustics::new(&ctx, next)
            .expect("pipeline")
            .render(&ctx)
            .expect("render");
        assert!(moved != before, "the frames differ");
        assert!(
            moved == bits(&fresh.spectral),
            "set_scene's frame differs from a fresh pipeline's"
        );
        before = moved;
    }
}
