#version 330 core
// Figure 7 step 2: colour writes are off and the stencil does the work; an empty shader
// with no discard lets the depth and stencil tests run before it (early tests).
void main() {
}
