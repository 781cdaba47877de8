// Shading for skinned meshes: the material's base colour (texture times factor) under the same
// key light, sky/ground ambient and camera-side fill as the bones (lit.frag). P2M_TEXTURED:
// the variant for textured materials (see skinned.vert).
#version 330 core
in vec3 v_world;
in vec3 v_normal;
#ifdef P2M_TEXTURED
in vec2 v_uv;
uniform sampler2D u_texture;
#endif
flat in vec4 v_base_colour;
uniform vec3 u_light_dir;  // unit, towards the light
uniform vec3 u_eye;
uniform vec3 u_tint;  // the instance's, times the material's base colour
out vec4 o_colour;
void main() {
  vec4 base = vec4(v_base_colour.rgb * u_tint, 1.0);
#ifdef P2M_TEXTURED
  base *= texture(u_texture, v_uv);
#endif
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;  // double-sided materials and inward normals light like their front
  float key = max(dot(n, u_light_dir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float fill = max(dot(n, v), 0.0);
  vec3 c = base.rgb * (0.22 + 0.18 * sky + 0.5 * key + 0.18 * fill);
  o_colour = vec4(min(c, vec3(1.0)), 1.0);
}
