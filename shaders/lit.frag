// Shading for bones and joints: a key light from above the camera, a sky/ground ambient and a
// camera-side fill, so the side facing the viewer is never black.
#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec4 v_colour;
uniform vec3 u_light_dir;  // unit, towards the light
uniform vec3 u_eye;
out vec4 o_colour;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;  // inside of a tube seen through its open end
  float key = max(dot(n, u_light_dir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float fill = max(dot(n, v), 0.0);
  vec3 h = normalize(u_light_dir + v);
  float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.18;
  vec3 c = v_colour.rgb * (0.18 + 0.17 * sky + 0.55 * key + 0.2 * fill) + vec3(spec);
  o_colour = vec4(min(c, vec3(1.0)), v_colour.a);
}
