#version 330 core
// Orthographic projection onto one tile of a slice stack (src/surface_caustics/slices.rs):
// the image plane is spanned by frame_u, frame_v; frame_n is the projection direction, whose
// offset dot(x, n) becomes the depth (clamped to the stack's range, or clipped to one slab's). Tile `tile` of `tiles` is stacked vertically in the atlas.
// Objects: location 1 the vertex normal, 2 the albedo (x). Cross-sections S': location 1 the
// refracted ray direction, 2 the horizontal irradiance E_h of four bands.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 value;
uniform vec3 frame_u;
uniform vec3 frame_v;
uniform vec3 frame_n;
uniform vec2 rect_min;
uniform vec2 rect_size;
uniform vec2 offset_range;
uniform int tiles;
uniform int tile;
uniform int clip_slab; // 1: offset_range is one slab's; the near and far planes clip to it
out vec3 world;
out vec3 attr_n;
out vec4 attr_v;
void main() {
    world = position;
    attr_n = normal;
    attr_v = value;
    vec2 uv = (vec2(dot(position, frame_u), dot(position, frame_v)) - rect_min) / rect_size;
    float y = (float(tile) + uv.y) / float(tiles);
    float depth = (dot(position, frame_n) - offset_range.x) / (offset_range.y - offset_range.x);
    if (clip_slab == 0) depth = clamp(depth, 0.0, 1.0);
    gl_Position = vec4(uv.x * 2.0 - 1.0, y * 2.0 - 1.0, depth * 2.0 - 1.0, 1.0);
}
