// Footprints: the unit disc (XZ plane) scaled and moved per instance, unlit.
#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_disc;  // xyz centre, w radius
layout(location = 3) in vec4 i_colour;
uniform mat4 u_view_proj;
out vec4 v_colour;
void main() {
  v_colour = i_colour;
  gl_Position = u_view_proj * vec4(i_disc.xyz + a_position * i_disc.w, 1.0);
}
