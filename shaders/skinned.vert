// Skinned meshes: four joint influences per vertex, blended on the GPU. Joint transforms (bind
// space -> display space) come as three rows of a 3x4 affine from a buffer texture, so any
// joint count fits (a uniform block holds only 16 KB in GL 3.3). Compiled twice: with
// P2M_TEXTURED defined for textured materials, without (no uv to interpolate) for plain ones.
//
// Lit per vertex, not per fragment: the light is diffuse only (no highlight to lose between
// vertices), and llvmpipe's cost for a dense mesh like BrainStem (61k triangles, most under a
// pixel) goes by the varyings it sets up per triangle: one colour instead of a position and a
// normal.
#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in uvec4 a_joints;
layout(location = 4) in vec4 a_weights;
layout(location = 5) in vec4 a_base_colour;  // the primitive's material factor (display values)
uniform mat4 u_view_proj;
uniform samplerBuffer u_joint_rows;
uniform vec3 u_light_dir;  // unit, towards the light
uniform vec3 u_eye;
uniform vec3 u_tint;  // the instance's, times the material's base colour
out vec3 v_colour;    // the lit base colour (times the texture in the fragment shader)
#ifdef P2M_TEXTURED
out vec2 v_uv;
#endif
mat4 joint_matrix(uint j) {
  int row = int(j) * 3;
  return transpose(mat4(texelFetch(u_joint_rows, row), texelFetch(u_joint_rows, row + 1), texelFetch(u_joint_rows, row + 2),
                        vec4(0.0, 0.0, 0.0, 1.0)));
}
void main() {
  mat4 m = a_weights.x * joint_matrix(a_joints.x) + a_weights.y * joint_matrix(a_joints.y) +
           a_weights.z * joint_matrix(a_joints.z) + a_weights.w * joint_matrix(a_joints.w);
  vec4 world = m * vec4(a_position, 1.0);
  // The blended linear part; exact for the rotations and uniform scales of skeletons.
  vec3 n = normalize(mat3(m) * a_normal);
  vec3 v = normalize(u_eye - world.xyz);
  if (dot(n, v) < 0.0) n = -n;  // double-sided materials and inward normals light like their front
  // The same key light, sky/ground ambient and camera-side fill as the bones (lit.frag).
  float key = max(dot(n, u_light_dir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float fill = max(dot(n, v), 0.0);
  v_colour = a_base_colour.rgb * u_tint * (0.22 + 0.18 * sky + 0.5 * key + 0.18 * fill);
#ifdef P2M_TEXTURED
  v_uv = a_uv;
#endif
  gl_Position = u_view_proj * world;
}
