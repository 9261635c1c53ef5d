#version 330 core
// Figure 7 step 2 (§4.2, and §5.2's reflective caustics): the back faces of the sub-volumes
// only mark the stencil, so they need their positions alone (caustic.vert's other attributes
// and outputs stay unset: the rasteriser interpolates nothing for them).
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
void main() {
    gl_Position = view_projection * vec4(position, 1.0);
}
