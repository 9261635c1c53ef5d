//! §4 under water, tier: animation. `set_scene` to another time, sun, water, object position or
//! image size renders as a fresh pipeline without linking.
use waterlight::scene::Scene;
use waterlight::underwater::Underwater;

mod common;
use common::*;

/// The water of `tests/scenes/underwater_flat.toml`: custom, a = 0.08 m⁻¹, b = 0.04 m⁻¹,
/// isotropic.
fn custom_water() -> waterlight::scene::Water {
    scene_file("underwater_flat").water
}

/// `Section::set_scene` keeps the compiled programs and leaves the image a fresh pipeline on
/// the new scene draws, bit for bit: fig8a at 64×48, then another surface time (the shafts'
/// and caustics' volumes), another sun (volumes and sky), other water (phase tables), the
/// teapot moved (objects) and another image size (targets).
#[test]
fn set_scene_keeps_the_programs_and_matches_a_new_pipeline() {
    use waterlight::kit::Section;
    let c = ctx();
    let mut scene = Scene::load("fig8a").unwrap();
    scene.set_size(64, 48).unwrap();
    let mut p = Underwater::new(&c, &scene).unwrap();
    let mut last = p.render(&c).unwrap().spectral;
    let mut later = scene.clone();
    later.surface.time = 0.5;
    let mut sun = later.clone();
    sun.sun.zenith = 50f32.to_radians();
    let mut water = sun.clone();
    water.water = custom_water();
    let mut moved = water.clone();
    moved.objects[0].position.x += 0.5;
    let mut resized = moved.clone();
    resized.set_size(48, 40).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (what, next) in [
        ("surface.time", later),
        ("sun", sun),
        ("water", water),
        ("objects", moved),
        ("image size", resized),
    ] {
        let linked = c.programs_linked();
        p.set_scene(&c, &next).unwrap();
        let kept = p.render(&c).unwrap().spectral;
        assert_eq!(c.programs_linked(), linked, "{what}: set_scene linked programs");
        let fresh = Underwater::new(&c, &next).unwrap().render(&c).unwrap().spectral;
        assert!(
            bits(&kept) == bits(&fresh),
            "{what}: the image differs from a new pipeline's"
        );
        assert!(bits(&kept) != bits(&last), "{what}: the new scene changed nothing");
        last = kept;
    }
}
