// The slice tile a fragment belongs to (slice.vert): fragments outside tile `tile` (rows
// [tile S, (tile + 1) S) of the atlas, S = tile_px) are discarded, so a triangle reaching past
// its slice's rectangle never spills into the neighbouring slice.
uniform int tile_px;
bool outside_tile(int t) {
    float y = gl_FragCoord.y - float(t * tile_px);
    return y < 0.0 || y >= float(tile_px);
}
// The texel of this fragment within its tile.
ivec2 tile_texel(int t) {
    return ivec2(gl_FragCoord.xy) - ivec2(0, t * tile_px);
}
