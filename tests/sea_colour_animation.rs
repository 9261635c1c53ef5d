//! §3 sea colour on the GPU, tier: animation. `set_scene` to a later surface time and a moved
//! sun renders as a fresh pipeline without linking.
mod common;

use waterlight::kit::Section;
use waterlight::scene::Scene;
use waterlight::sea_colour::{Scattering, SeaColour};

/// `set_scene` to a later surface time, then to a moved sun, keeps every compiled program and
/// renders the same bytes as a pipeline built afresh for the new scene.
#[test]
fn set_scene_keeps_the_programs_and_matches_a_fresh_pipeline() {
    let ctx = common::ctx();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let render = |p: &SeaColour| p.render(&ctx, Scattering::Double, None).unwrap();
    let mut s = Scene::load("fig3a").unwrap();
    s.set_size(64, 48).unwrap();
    let mut p = SeaColour::new(&ctx, &s).unwrap();
    let mut before = bits(&render(&p).spectral);
    let mut later = s.clone();
    later.surface.time += 1.5;
    let mut moved = later.clone();
    moved.sun.zenith += 0.2;
    moved.sun.azimuth += 0.5;
    for (what, next) in [("surface time", later), ("sun direction", moved)] {
        let linked = ctx.programs_linked();
        p.set_scene(&ctx, &next).unwrap();
        let got = render(&p);
        assert_eq!(ctx.programs_linked(), linked, "{what}: set_scene linked programs");
        let fresh = render(&SeaColour::new(&ctx, &next).unwrap());
        let spectral = bits(&got.spectral);
        assert!(spectral == bits(&fresh.spectral), "{what}: spectral radiance differs");
        assert!(
            bits(&got.image.pixels.concat()) == bits(&fresh.image.pixels.concat()),
            "{what}: image differs"
        );
        assert!(spectral != before, "{what}: the image did not change");
        before = spectral;
    }
}
