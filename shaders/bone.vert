// Bones: the unit tube (y from 0 to 1, unit radius) stretched between two joints and tapered.
#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_from;  // xyz joint, w radius there
layout(location = 3) in vec4 i_to;
layout(location = 4) in vec4 i_colour;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_colour;
void main() {
  vec3 axis = i_to.xyz - i_from.xyz;
  float len = max(length(axis), 1e-20);
  vec3 a = axis / len;
  vec3 helper = abs(a.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 u = normalize(cross(helper, a));
  vec3 w = cross(a, u);
  vec3 radial = u * a_normal.x + w * a_normal.z;
  float r = mix(i_from.w, i_to.w, a_position.y);
  v_world = i_from.xyz + a * (a_position.y * len) + radial * r;
  // A cone's normal leans towards its narrow end by the slope (r_from - r_to) / length.
  v_normal = normalize(radial * len + a * (i_from.w - i_to.w));
  v_colour = i_colour;
  gl_Position = u_view_proj * vec4(v_world, 1.0);
}
