#version 330 core
// A full-screen pass at the far plane (window depth 1): drawn last with depth test LEQUAL, it
// shades only the pixels nothing else covered (early depth test: no cost elsewhere).
layout(location = 0) in vec2 position;
void main() {
    gl_Position = vec4(position, 1.0, 1.0);
}
