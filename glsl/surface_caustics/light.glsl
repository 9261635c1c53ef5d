// The Lambertian light of §5 (src/surface_caustics/model.rs); the shadow maps are shadow.glsl.
const float PI = 3.14159265358979;

// Sand ripple marks (BottomPattern::Ripples in src/scene/mod.rs).
float ripple(vec2 p) {
    return 0.85 + 0.15 * sin(2.0 * PI * p.x / 0.7 + 0.8 * sin(2.0 * PI * p.y / 3.1));
}
