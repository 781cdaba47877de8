// Shading for skinned meshes: the colour lit per vertex (skinned.vert), times the base colour
// texture for textured materials (P2M_TEXTURED), clamped after the texture as before.
#version 330 core
in vec3 v_colour;
#ifdef P2M_TEXTURED
in vec2 v_uv;
uniform sampler2D u_texture;
#endif
out vec4 o_colour;
void main() {
#ifdef P2M_TEXTURED
  o_colour = vec4(min(v_colour * texture(u_texture, v_uv).rgb, vec3(1.0)), 1.0);
#else
  o_colour = vec4(min(v_colour, vec3(1.0)), 1.0);
#endif
}
