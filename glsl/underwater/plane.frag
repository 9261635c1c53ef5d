#version 330 core
// The horizontal irradiance E_h of one cross-section, added up over the volumes (blend ONE, ONE).
in vec4 e;
out vec4 colour;
void main() {
    colour = e;
}
