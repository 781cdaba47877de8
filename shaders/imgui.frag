// Dear ImGui's fragments: the vertex colour times the bound texture (font atlas or a viewport).
#version 330 core
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D u_texture;
out vec4 o_colour;
void main() { o_colour = v_colour * texture(u_texture, v_uv); }
