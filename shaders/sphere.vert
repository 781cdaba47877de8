// Joint spheres: the unit sphere scaled and moved per instance.
#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_sphere;  // xyz centre, w radius
layout(location = 3) in vec4 i_colour;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_colour;
void main() {
  v_world = i_sphere.xyz + a_position * i_sphere.w;
  v_normal = a_normal;
  v_colour = i_colour;
  gl_Position = u_view_proj * vec4(v_world, 1.0);
}
