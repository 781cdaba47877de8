// Our Dear ImGui renderer: one program, one VAO with a streamed vertex and index buffer, the font
// atlas as a texture, scissored draw commands. GL state it changes is restored to the renderer's
// defaults each frame, so the 3D viewports and the UI can share one context.
#include "app/studio/imgui_renderer.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <glad/gl.h>
#include <imgui.h>

#include "engine/render/p2m_shaders.h"
#include "engine/render/shader_program.h"

namespace p2m::studio {

struct ImGuiRenderer::Impl {
  GLuint program = 0, vao = 0, vbo = 0, ibo = 0, font_texture = 0;
  GLint u_projection = -1, u_texture = -1;
  ~Impl() {
    if (font_texture) glDeleteTextures(1, &font_texture);
    if (ibo) glDeleteBuffers(1, &ibo);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
    if (program) glDeleteProgram(program);
    if (ImGui::GetCurrentContext()) {
      ImGuiIO& io = ImGui::GetIO();
      io.Fonts->SetTexID(nullptr);
      io.BackendRendererName = nullptr;
    }
  }
};

ImGuiRenderer::ImGuiRenderer() : impl_(std::make_unique<Impl>()) {}
ImGuiRenderer::ImGuiRenderer(ImGuiRenderer&&) noexcept = default;
ImGuiRenderer& ImGuiRenderer::operator=(ImGuiRenderer&&) noexcept = default;
ImGuiRenderer::~ImGuiRenderer() = default;

Result<ImGuiRenderer> ImGuiRenderer::create() {
  IM_ASSERT(ImGui::GetCurrentContext() && "create the ImGui context (ImGui::CreateContext) before the renderer");
  ImGuiRenderer r;
  Impl& m = *r.impl_;
  auto program = render::link_program("imgui", render::shaders::kImguiVert, render::shaders::kImguiFrag);
  if (!program) return program.status();
  m.program = *program;
  m.u_projection = glGetUniformLocation(m.program, "u_projection");
  m.u_texture = glGetUniformLocation(m.program, "u_texture");

  glGenVertexArrays(1, &m.vao);
  glGenBuffers(1, &m.vbo);
  glGenBuffers(1, &m.ibo);
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);
  const auto stride = static_cast<GLsizei>(sizeof(ImDrawVert));
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
  glBindVertexArray(0);

  // The font atlas: ImGui's embedded default font, RGBA so every texture samples the same way.
  ImGuiIO& io = ImGui::GetIO();
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
  glGenTextures(1, &m.font_texture);
  glBindTexture(GL_TEXTURE_2D, m.font_texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  glBindTexture(GL_TEXTURE_2D, 0);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(m.font_texture)));
  io.BackendRendererName = "p2m_studio_gl33";
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;  // glDrawElementsBaseVertex: > 64k vertices
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    return Status::error(format_error("imgui renderer", 0, "OpenGL error while creating", "GL_NO_ERROR", std::to_string(e)));
  return r;
}

namespace {

// The parts of `image` inside the regions that draw its command, copied from its source
// framebuffer (GL coordinates are bottom-up on both sides, whatever their storage, so no flip). Blits ignore blending but not the
// scissor, which is off for them.
void blit_image(const BlitImage& b, const std::vector<RedrawRegion>& regions, int fb_height, unsigned target) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, b.source.framebuffer);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
  glDisable(GL_SCISSOR_TEST);
  for (const RedrawRegion& r : regions) {
    if (b.command < r.first_command) continue;
    const PixelRect p = intersect(r.rect, b.screen);
    if (p.empty()) continue;
    glBlitFramebuffer(p.x0 - b.image.x0, b.image.y1 - p.y1, p.x1 - b.image.x0, b.image.y1 - p.y0,  // source, bottom-up
                      p.x0, fb_height - p.y1, p.x1, fb_height - p.y0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glEnable(GL_SCISSOR_TEST);
}

// The pixels a command's triangles can cover.
PixelRect command_bounds(const ImDrawList& list, const ImDrawCmd& cmd, ImVec2 off, ImVec2 scale) {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (unsigned e = 0; e < cmd.ElemCount; ++e) {
    const ImDrawVert& v = list.VtxBuffer.Data[list.IdxBuffer.Data[cmd.IdxOffset + e] + cmd.VtxOffset];
    x0 = std::min(x0, v.pos.x), y0 = std::min(y0, v.pos.y), x1 = std::max(x1, v.pos.x), y1 = std::max(y1, v.pos.y);
  }
  if (x1 < x0) return {};
  return covering((x0 - off.x) * scale.x, (y0 - off.y) * scale.y, (x1 - off.x) * scale.x, (y1 - off.y) * scale.y);
}

}  // namespace

Status ImGuiRenderer::render(const ImDrawData* data, int fb_width, int fb_height, const std::vector<RedrawRegion>* only,
                             const std::vector<BlitImage>* blits) {
  if (!data || fb_width <= 0 || fb_height <= 0) return Status::ok();
  Impl& m = *impl_;
  glViewport(0, 0, fb_width, fb_height);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_SCISSOR_TEST);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);

  // Pixel space (display_pos at the top left) to clip space, y down.
  const float l = data->DisplayPos.x, r = data->DisplayPos.x + data->DisplaySize.x;
  const float t = data->DisplayPos.y, b = data->DisplayPos.y + data->DisplaySize.y;
  const float projection[4][4] = {{2.0f / (r - l), 0, 0, 0},
                                  {0, 2.0f / (t - b), 0, 0},
                                  {0, 0, -1, 0},
                                  {(r + l) / (l - r), (t + b) / (b - t), 0, 1}};
  glUseProgram(m.program);
  glUniformMatrix4fv(m.u_projection, 1, GL_FALSE, &projection[0][0]);
  glUniform1i(m.u_texture, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);

  const ImVec2 clip_off = data->DisplayPos, clip_scale = data->FramebufferScale;
  GLint target = 0;  // the canvas: blits read from a viewport and write here
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  static const std::vector<BlitImage> no_blits;
  const std::vector<BlitImage>& blit_list = blits ? *blits : no_blits;
  const std::vector<RedrawRegion> whole = redraw_regions({{0, 0, fb_width, fb_height}}, blit_list);
  const std::vector<RedrawRegion>& limits = only ? *only : whole;
  size_t next_blit = 0;
  int index = 0;
  for (int n = 0; n < data->CmdListsCount; ++n) {
    const ImDrawList* list = data->CmdLists[n];
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->VtxBuffer.Size) * static_cast<GLsizeiptr>(sizeof(ImDrawVert)),
                 list->VtxBuffer.Data, GL_STREAM_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->IdxBuffer.Size) * static_cast<GLsizeiptr>(sizeof(ImDrawIdx)),
                 list->IdxBuffer.Data, GL_STREAM_DRAW);
    for (int c = 0; c < list->CmdBuffer.Size; ++c, ++index) {
      const ImDrawCmd& cmd = list->CmdBuffer[c];
      while (next_blit < blit_list.size() && blit_list[next_blit].command < index) ++next_blit;
      if (next_blit < blit_list.size() && blit_list[next_blit].command == index) {
        blit_image(blit_list[next_blit], limits, fb_height, static_cast<unsigned>(target));
        continue;
      }
      if (cmd.UserCallback) {
        // ImDrawCallback_ResetRenderState is not used by the studio; other callbacks run as given.
        if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
        continue;
      }
      // One draw per limit its triangles overlap: llvmpipe bins by scissor, so pixels outside cost
      // nothing, but each draw shades all the command's vertices, so limits it misses are skipped.
      const PixelRect drawn = intersect(command_scissor(cmd, *data), command_bounds(*list, cmd, clip_off, clip_scale));
      if (drawn.empty()) continue;
      glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::intptr_t>(cmd.GetTexID())));
      for (const RedrawRegion& lim : limits) {
        if (index < lim.first_command) continue;  // under an opaque image there
        const PixelRect s = intersect(drawn, lim.rect);
        if (s.empty()) continue;
        glScissor(s.x0, fb_height - s.y1, s.x1 - s.x0, s.y1 - s.y0);
        glDrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                                 sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                                 reinterpret_cast<void*>(static_cast<std::intptr_t>(cmd.IdxOffset * sizeof(ImDrawIdx))),
                                 static_cast<GLint>(cmd.VtxOffset));
      }
    }
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(target));
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    return Status::error(format_error("imgui renderer", 0, "OpenGL error while drawing the UI", "GL_NO_ERROR", std::to_string(e)));
  return Status::ok();
}

render::Image read_framebuffer(int width, int height) {
  render::Image image;
  image.width = width;
  image.height = height;
  std::vector<std::uint8_t> bottom_up(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  image.rgba.resize(bottom_up.size());
  const size_t row = static_cast<size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::memcpy(&image.rgba[static_cast<size_t>(y) * row], &bottom_up[static_cast<size_t>(height - 1 - y) * row], row);
  return image;
}

void finish_gl() { glFinish(); }

}  // namespace p2m::studio
