// Renderer: instanced unit meshes (tube, sphere, disc), skinned meshes blended on the GPU, plus
// streamed flat geometry, drawn into a multisampled framebuffer and resolved into whatever
// framebuffer was bound.
#include "engine/render/renderer.h"

#include <glad/gl.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "engine/check.h"
#include "engine/render/mesh_cache.h"
#include "engine/render/mesh_lod.h"
#include "engine/render/meshes.h"
#include "engine/render/p2m_shaders.h"
#include "engine/render/screen_cover.h"
#include "engine/render/shader_program.h"

namespace p2m::render {

static_assert(sizeof(BoneInstance) == 12 * sizeof(float), "bone instances are three vec4s");
static_assert(sizeof(SphereInstance) == 8 * sizeof(float), "sphere instances are two vec4s");
static_assert(sizeof(DiscInstance) == 8 * sizeof(float), "disc instances are two vec4s");
static_assert(sizeof(FlatVertex) == 7 * sizeof(float), "flat vertices are vec3 + vec4");

namespace {

struct MeshGl {
  GLuint vao = 0, vertices = 0, indices = 0, instances = 0;
  GLsizei index_count = 0;
  GLsizei instance_count = 0;  // uploaded for this frame
};

// A unit mesh at locations 0 (position) and 1 (normal), plus per-instance vec4s from 2 on.
MeshGl make_instanced_mesh(const MeshData& m, int instance_vec4s) {
  MeshGl g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vertices);
  glBindBuffer(GL_ARRAY_BUFFER, g.vertices);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(float)), m.vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glGenBuffers(1, &g.indices);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indices);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)), m.indices.data(), GL_STATIC_DRAW);
  g.index_count = static_cast<GLsizei>(m.indices.size());
  glGenBuffers(1, &g.instances);
  glBindBuffer(GL_ARRAY_BUFFER, g.instances);
  const GLsizei stride = static_cast<GLsizei>(instance_vec4s * 4 * sizeof(float));
  for (int i = 0; i < instance_vec4s; ++i) {
    glEnableVertexAttribArray(2 + i);
    glVertexAttribPointer(2 + i, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(static_cast<size_t>(i) * 4 * sizeof(float)));
    glVertexAttribDivisor(2 + i, 1);
  }
  glBindVertexArray(0);
  return g;
}

void destroy(MeshGl& g) {
  glDeleteBuffers(1, &g.vertices);
  glDeleteBuffers(1, &g.indices);
  glDeleteBuffers(1, &g.instances);
  glDeleteVertexArrays(1, &g.vao);
  g = {};
}

// The instances of one frame go up once (the hidden-bone pass draws the same ones again).
template <class T>
GLsizei upload_instances(MeshGl& g, const std::vector<T>& items) {
  if (!items.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, g.instances);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(items.size() * sizeof(T)), items.data(), GL_STREAM_DRAW);
  }
  return g.instance_count = static_cast<GLsizei>(items.size());
}

void draw_instances(const MeshGl& g) {
  if (g.instance_count == 0) return;
  glBindVertexArray(g.vao);
  glDrawElementsInstanced(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr, g.instance_count);
}

// `source` with `#define name` after its #version line (which must stay the first directive).
std::string with_define(const char* source, const char* name) {
  std::string s = source;
  const size_t version = s.find("#version");
  const size_t line_end = version == std::string::npos ? std::string::npos : s.find('\n', version);
  P2M_CHECK(line_end != std::string::npos, "a shader source has a #version line to put the define after");
  return s.insert(line_end + 1, std::string("#define ") + name + "\n");
}

double cpu_ms(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// RendererOptions::time_passes: glFinish at the end of each pass, so the rasterizer threads'
// work lands in the pass that queued it.
class PassTimer {
 public:
  void start(bool on, std::vector<PassTime>& out) {
    out_ = on ? &out : nullptr;
    if (!out_) return;
    out_->clear();
    glFinish();
    mark();
  }
  void end(const char* name) {
    if (!out_) return;
    const double caller = cpu_ms(CLOCK_THREAD_CPUTIME_ID);  // before glFinish, which only waits
    glFinish();
    const double all = cpu_ms(CLOCK_PROCESS_CPUTIME_ID);
    out_->push_back({name, all - all_, caller - caller_});
    mark();
  }

 private:
  void mark() {
    caller_ = cpu_ms(CLOCK_THREAD_CPUTIME_ID);
    all_ = cpu_ms(CLOCK_PROCESS_CPUTIME_ID);
  }
  std::vector<PassTime>* out_ = nullptr;
  double caller_ = 0, all_ = 0;
};

// How many pixels one bind-space unit of a mesh can span on screen this frame: the joints' largest
// scale (bind -> display) over the depth of the nearest corner of the mesh's bounds. Infinite
// (the full mesh) without bounds or when the mesh reaches the near plane.
float pixels_per_bind_unit(const MeshInstance& mi, const glm::mat4& view, float px_per_unit_at_1, float near_plane) {
  if (mi.bounds.empty()) return std::numeric_limits<float>::infinity();
  float nearest = std::numeric_limits<float>::infinity();
  for (int c = 0; c < 8; ++c) nearest = std::min(nearest, -(view * glm::vec4(mi.bounds.corner(c), 1.0f)).z);
  if (!(nearest > near_plane)) return std::numeric_limits<float>::infinity();
  float scale = 0.0f;
  for (const glm::mat4& j : mi.joints)
    for (int c = 0; c < 3; ++c) scale = std::max(scale, glm::length(glm::vec3(j[c])));
  return scale * px_per_unit_at_1 / nearest;
}

}  // namespace

// Bones hidden by a mesh are drawn again over it at this opacity, so the skeleton reads through.
constexpr float kHiddenBoneAlpha = 0.35f;

struct Renderer::Impl {
  GLuint bone_program = 0, sphere_program = 0, disc_program = 0, flat_program = 0;
  GLuint skinned_program = 0, skinned_textured_program = 0;  // plain and textured materials
  MeshCache meshes;
  Status mesh_lod_status;
  long long mesh_triangles_drawn = 0;
  GLuint joint_buffer = 0, joint_texture = 0;  // the buffer texture of joint rows
  std::vector<glm::vec4> joint_rows;
  MeshGl disc;
  MeshGl tubes[kTubeLevelCount];      // by kTubeLevels
  MeshGl spheres[kSphereLevelCount];  // by kSphereLevels
  std::vector<BoneInstance> tube_lists[kTubeLevelCount];
  std::vector<SphereInstance> sphere_lists[kSphereLevelCount];
  GLuint flat_vao = 0, flat_vbo = 0;
  int samples = 0;
  bool time_passes = false;
  std::vector<PassTime> pass_times;
  PassTimer timer;
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  int msaa_width = 0, msaa_height = 0;
  bool abandoned = false;  // abandon_gl_objects: nothing to delete

  ~Impl() {
    if (abandoned) return;
    for (GLuint p : {bone_program, sphere_program, disc_program, flat_program, skinned_program, skinned_textured_program})
      if (p) glDeleteProgram(p);
    if (joint_texture) glDeleteTextures(1, &joint_texture);
    if (joint_buffer) glDeleteBuffers(1, &joint_buffer);
    for (MeshGl& tube : tubes)
      if (tube.vao) destroy(tube);
    for (MeshGl& sphere : spheres)
      if (sphere.vao) destroy(sphere);
    if (disc.vao) destroy(disc);
    if (flat_vbo) glDeleteBuffers(1, &flat_vbo);
    if (flat_vao) glDeleteVertexArrays(1, &flat_vao);
    release_msaa();
  }
  // `px_per_unit_at_1`: pixels per display unit one unit in front of the eye.
  void draw_meshes(const std::vector<MeshInstance>& items, const glm::mat4& view, float px_per_unit_at_1, float near_plane) {
    mesh_triangles_drawn = 0;
    if (items.empty()) return;
    for (const MeshInstance& mi : items) {
      if (!mi.mesh || mi.joints.size() != mi.mesh->bind.size()) continue;  // a mismatch is the builder's bug
      const SkinnedMeshGl& g = meshes.get(mi.mesh);
      const float px_per_bind_unit = pixels_per_bind_unit(mi, view, px_per_unit_at_1, near_plane);
      joint_rows.clear();
      for (const glm::mat4& j : mi.joints)
        for (int r = 0; r < 3; ++r) joint_rows.push_back(glm::vec4(j[0][r], j[1][r], j[2][r], j[3][r]));
      glBindBuffer(GL_TEXTURE_BUFFER, joint_buffer);
      glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(joint_rows.size() * sizeof(glm::vec4)), joint_rows.data(), GL_STREAM_DRAW);
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_BUFFER, joint_texture);
      glBindVertexArray(g.vao);
      GLuint program = 0;
      for (const MeshBatchGl& b : g.batches) {
        // Plain materials get the program without uvs: llvmpipe sets up every varying per triangle.
        if (const GLuint p = b.texture >= 0 ? skinned_textured_program : skinned_program; p != program) {
          program = p;
          glUseProgram(program);
          glUniform3f(glGetUniformLocation(program, "u_tint"), mi.tint.r, mi.tint.g, mi.tint.b);
        }
        if (b.texture >= 0) {
          glActiveTexture(GL_TEXTURE1);
          glBindTexture(GL_TEXTURE_2D, g.textures[static_cast<size_t>(b.texture)]);
          glActiveTexture(GL_TEXTURE0);
        }
        if (b.double_sided) glDisable(GL_CULL_FACE);
        else glEnable(GL_CULL_FACE);
        const MeshLodGl& level = b.levels[static_cast<size_t>(choose_lod_level(b.stats, px_per_bind_unit))];
        mesh_triangles_drawn += level.index_count / 3;
        glDrawElements(GL_TRIANGLES, level.index_count, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(static_cast<size_t>(level.first_index) * sizeof(std::uint32_t)));
      }
    }
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
  }
  void release_msaa() {
    if (msaa_fbo) glDeleteFramebuffers(1, &msaa_fbo);
    if (msaa_colour) glDeleteRenderbuffers(1, &msaa_colour);
    if (msaa_depth) glDeleteRenderbuffers(1, &msaa_depth);
    msaa_fbo = msaa_colour = msaa_depth = 0;
    msaa_width = msaa_height = 0;
  }
  Status ensure_msaa(int w, int h) {
    if (msaa_fbo && msaa_width == w && msaa_height == h) return Status::ok();
    release_msaa();
    glGenRenderbuffers(1, &msaa_colour);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glGenRenderbuffers(1, &msaa_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release_msaa();
      return Status::error(format_error("renderer", 0, "multisampled framebuffer incomplete", "GL_FRAMEBUFFER_COMPLETE",
                                        "status 0x" + std::to_string(status)));
    }
    msaa_width = w;
    msaa_height = h;
    return Status::ok();
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

int Renderer::msaa_samples() const { return impl_->samples; }
void Renderer::abandon_gl_objects() {
  if (!impl_) return;
  impl_->abandoned = true;
  impl_->meshes.abandon();
}
const Status& Renderer::mesh_lod_status() const { return impl_->mesh_lod_status; }
int Renderer::mesh_lods_pending() const { return impl_->meshes.lods_pending(); }
long long Renderer::mesh_triangles_drawn() const { return impl_->mesh_triangles_drawn; }
const std::vector<PassTime>& Renderer::pass_times() const { return impl_->pass_times; }

Result<Renderer> Renderer::create(const RendererOptions& options) {
  if (!glCreateShader)
    return Status::error(format_error("renderer", 0, "OpenGL is not loaded", "render::load_gl before Renderer::create", "no entry points"));
  Renderer r;
  Impl& m = *r.impl_;
  const std::string textured_vs = with_define(shaders::kSkinnedVert, "P2M_TEXTURED");
  const std::string textured_fs = with_define(shaders::kMeshFrag, "P2M_TEXTURED");
  struct {
    const char* name;
    const char* vs;
    const char* fs;
    GLuint* out;
  } programs[] = {{"bone", shaders::kBoneVert, shaders::kLitFrag, &m.bone_program},
                  {"sphere", shaders::kSphereVert, shaders::kLitFrag, &m.sphere_program},
                  {"disc", shaders::kDiscVert, shaders::kFlatFrag, &m.disc_program},
                  {"flat", shaders::kFlatVert, shaders::kFlatFrag, &m.flat_program},
                  {"skinned", shaders::kSkinnedVert, shaders::kMeshFrag, &m.skinned_program},
                  {"skinned_textured", textured_vs.c_str(), textured_fs.c_str(), &m.skinned_textured_program}};
  for (auto& p : programs) {
    auto linked = link_program(p.name, p.vs, p.fs);
    if (!linked) return linked.status();
    *p.out = *linked;
  }
  for (int l = 0; l < kTubeLevelCount; ++l) m.tubes[l] = make_instanced_mesh(unit_tube(kTubeLevels[l]), 3);
  for (int l = 0; l < kSphereLevelCount; ++l)
    m.spheres[l] = make_instanced_mesh(unit_sphere(kSphereLevels[l].rings, kSphereLevels[l].segments), 2);
  m.disc = make_instanced_mesh(unit_disc(24), 2);

  glGenBuffers(1, &m.joint_buffer);
  glGenTextures(1, &m.joint_texture);
  glBindBuffer(GL_TEXTURE_BUFFER, m.joint_buffer);
  glBindTexture(GL_TEXTURE_BUFFER, m.joint_texture);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, m.joint_buffer);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  for (GLuint p : {m.skinned_program, m.skinned_textured_program}) {
    glUseProgram(p);
    glUniform1i(glGetUniformLocation(p, "u_joint_rows"), 0);
    if (const GLint l = glGetUniformLocation(p, "u_texture"); l >= 0) glUniform1i(l, 1);
  }
  glUseProgram(0);

  glGenVertexArrays(1, &m.flat_vao);
  glBindVertexArray(m.flat_vao);
  glGenBuffers(1, &m.flat_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.flat_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), reinterpret_cast<void*>(offsetof(FlatVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), reinterpret_cast<void*>(offsetof(FlatVertex, colour)));
  glBindVertexArray(0);

  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  m.samples = options.msaa_samples > 1 ? std::min(options.msaa_samples, static_cast<int>(max_samples)) : 0;
  if (m.samples < 2) m.samples = 0;
  m.time_passes = options.time_passes;
  if (!options.mesh_lod) {
    m.mesh_lod_status = Status::error("mesh levels of detail are off");
  } else if (const Result<const MeshoptApi*> api = meshopt_api(); !api) {
    m.mesh_lod_status = api.status();
  } else {
    m.meshes.set_lod(*api);
    m.meshes.set_async_lod(options.mesh_lod_async);
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    return Status::error(format_error("renderer", 0, "OpenGL error while creating the renderer", "GL_NO_ERROR", "0x" + std::to_string(e)));
  return r;
}

Status Renderer::draw(const Scene& scene, const Camera& camera, int width, int height) {
  if (width < 1 || height < 1)
    return Status::error(format_error("renderer", 0, "bad viewport", "a positive size", std::to_string(width) + "x" + std::to_string(height)));
  Impl& m = *impl_;
  if (m.abandoned)
    return Status::error(format_error("renderer", 0, "drawing after abandon_gl_objects", "a renderer whose context lives", "abandoned"));
  m.timer.start(m.time_passes, m.pass_times);
  GLint target_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target_fbo);
  if (m.samples > 0) {
    if (Status s = m.ensure_msaa(width, height); !s) return s;
    glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
  }
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const glm::mat4 view_proj = camera.projection(aspect) * camera.view();
  glViewport(0, 0, width, height);
  glClearColor(scene.background.r, scene.background.g, scene.background.b, scene.background.a);
  glClearDepth(1.0);
  // The whole buffer: llvmpipe clears whole tiles without shading, a scissored clear costs more.
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  m.timer.end("clear");

  // The key light follows the camera: above it and a little to its left, so the visible side
  // of every bone is lit whatever the orbit.
  const glm::vec3 eye = camera.eye();
  const glm::vec3 back = glm::normalize(eye - camera.target);
  const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
  const glm::vec3 light = glm::normalize(back * 0.55f + glm::vec3(0, 1, 0) * 0.8f - right * 0.35f);
  for (GLuint p : {m.bone_program, m.sphere_program, m.disc_program, m.flat_program, m.skinned_program, m.skinned_textured_program}) {
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    if (const GLint l = glGetUniformLocation(p, "u_light_dir"); l >= 0) glUniform3fv(l, 1, glm::value_ptr(light));
    if (const GLint l = glGetUniformLocation(p, "u_eye"); l >= 0) glUniform3fv(l, 1, glm::value_ptr(eye));
  }

  // The ground layers paint in order without writing depth; everything on them stays visible.
  // They come first, onto a depth buffer cleared to the far plane that every unclipped
  // fragment passes, so testing depth would only cost llvmpipe a read per sample.
  glDisable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram(m.flat_program);
  glBindVertexArray(m.flat_vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.flat_vbo);
  const auto draw_flat = [](const std::vector<FlatVertex>& v, GLenum mode) {
    if (v.empty()) return;
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(FlatVertex)), v.data(), GL_STREAM_DRAW);
    glDrawArrays(mode, 0, static_cast<GLsizei>(v.size()));
  };
  draw_flat(scene.ground_triangles, GL_TRIANGLES);
  draw_flat(scene.ground_lines, GL_LINES);
  draw_flat(scene.path_triangles, GL_TRIANGLES);
  glUseProgram(m.disc_program);
  upload_instances(m.disc, scene.footprints);
  draw_instances(m.disc);
  m.timer.end("ground");

  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glCullFace(GL_BACK);
  const glm::mat4 view = camera.view();
  const float px_per_unit_at_1 = 0.5f * static_cast<float>(height) / std::tan(0.5f * camera.fov_y_rad);
  m.draw_meshes(scene.meshes, view, px_per_unit_at_1, camera.near_plane);
  m.timer.end("meshes");
  glEnable(GL_CULL_FACE);
  // Each joint sphere and bone to its tessellation level (meshes.h) by its radius in pixels:
  // r * cot(fov / 2) * (height / 2) at its distance in front of the eye (a bone: its wider end,
  // at the nearer one). llvmpipe's time in the skeleton passes goes by triangles, and most
  // spheres and bones are a few pixels across.
  const auto radius_px = [&](glm::vec3 centre, float radius) {
    const float depth = -(view * glm::vec4(centre, 1.0f)).z;
    return depth > camera.near_plane ? radius * px_per_unit_at_1 / depth : 1e30f;
  };
  for (auto& list : m.sphere_lists) list.clear();
  for (const SphereInstance& j : scene.joints) m.sphere_lists[sphere_level(radius_px(j.centre, j.radius))].push_back(j);
  for (auto& list : m.tube_lists) list.clear();
  for (const BoneInstance& b : scene.bones) {
    const float r = std::max(radius_px(b.from, std::max(b.radius_from, b.radius_to)), radius_px(b.to, std::max(b.radius_from, b.radius_to)));
    m.tube_lists[tube_level(r)].push_back(b);
  }
  for (int l = 0; l < kTubeLevelCount; ++l) upload_instances(m.tubes[l], m.tube_lists[l]);
  for (int l = 0; l < kSphereLevelCount; ++l) upload_instances(m.spheres[l], m.sphere_lists[l]);
  const auto draw_skeletons = [&] {
    glUseProgram(m.bone_program);
    for (const MeshGl& tube : m.tubes) draw_instances(tube);
    glUseProgram(m.sphere_program);
    for (const MeshGl& sphere : m.spheres) draw_instances(sphere);
  };
  draw_skeletons();
  m.timer.end("skeletons");
  const PixelRect hide = mesh_rect(scene, view_proj, width, height);
  if (!hide.empty() && (!scene.bones.empty() || !scene.joints.empty())) {
    // Where a mesh is in front, a faint copy: the skeleton inside shows. Only inside the meshes'
    // rectangle, so llvmpipe drops every other bone at set-up (a skeleton without a mesh beside
    // it looks as in a scene without meshes) and the pass costs what the meshed bones cost.
    glEnable(GL_SCISSOR_TEST);
    glScissor(hide.x0, hide.y0, hide.x1 - hide.x0, hide.y1 - hide.y0);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendColor(0, 0, 0, kHiddenBoneAlpha);
    glBlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
    draw_skeletons();
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LEQUAL);
    m.timer.end("hidden_skeletons");
  }
  glBindVertexArray(0);
  glDisable(GL_CULL_FACE);

  if (m.samples > 0) {
    // llvmpipe resolves by shading every pixel with four sample fetches, the costliest pass of
    // a frame of bones: resolve only the bands of rows the scene drew in (screen_cover.h), and
    // clear the rest of the target to the background, which is what resolving it would give.
    const std::vector<PixelRect> bands = content_bands(scene, view_proj, width, height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(target_fbo));
    if (bands.size() != 1 || !(bands[0] == PixelRect{0, 0, width, height})) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(0, 0, width, height);
      glClear(GL_COLOR_BUFFER_BIT);
      glDisable(GL_SCISSOR_TEST);
    }
    for (const PixelRect& r : bands)
      glBlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target_fbo));
    m.timer.end("resolve");
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    return Status::error(format_error("renderer", 0, "OpenGL error while drawing", "GL_NO_ERROR", "0x" + std::to_string(e)));
  return Status::ok();
}

}  // namespace p2m::render
