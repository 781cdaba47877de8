// The OpenGL 3.3 core renderer: draws a Scene seen by a Camera into the framebuffer bound at
// the call (a window's or an offscreen one). It owns GL objects, so create, draw and destroy
// it with the same context current, after render::load_gl.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/render/camera.h"
#include "engine/render/scene.h"
#include "engine/status.h"

namespace p2m::render {

struct RendererOptions {
  int msaa_samples = 4;  // 0 or 1: no multisampling
  // Skinned meshes drawn small use a coarser level of detail (mesh_lod.h: within a pixel of the
  // full mesh, its triangles small on screen). Off: every triangle, always.
  bool mesh_lod = true;
  // Build a new mesh's levels on a worker thread and draw it whole until they are ready (the studio:
  // no late frame when a dense mesh appears). Off: built before the mesh's first draw.
  bool mesh_lod_async = false;
  // Measurement only: finish the GL work after each pass of a draw and record its CPU time
  // (pass_times). Serialises the driver, so a frame gets slower.
  bool time_passes = false;
};

// One pass of the last draw, with RendererOptions::time_passes. On llvmpipe the calling thread
// shades vertices and bins triangles; its rasterizer threads do the rest, counted in cpu_ms.
struct PassTime {
  std::string name;       // clear, ground, meshes, skeletons, hidden_skeletons, resolve
  double cpu_ms = 0;      // process CPU time, all threads
  double caller_ms = 0;   // the calling thread's part of it
};

class Renderer {
 public:
  static Result<Renderer> create(const RendererOptions& options = {});
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  // Draws into the viewport (0, 0, width, height) of the currently bound draw framebuffer.
  Status draw(const Scene& scene, const Camera& camera, int width, int height);
  int msaa_samples() const;
  // Whether meshes get levels of detail: asked for, and meshoptimizer loaded (the message says why not).
  const Status& mesh_lod_status() const;
  // Skinned-mesh triangles the last draw submitted, after choosing levels of detail.
  long long mesh_triangles_drawn() const;
  // Meshes whose levels of detail a worker is still building (RendererOptions::mesh_lod_async).
  int mesh_lods_pending() const;
  // For a context that goes away while another one is current: forgets the GL objects without
  // deleting them (the context's end frees them; deleting now would hit the current context's
  // objects of the same names). The renderer cannot draw after this.
  void abandon_gl_objects();
  // The passes of the last draw (empty unless RendererOptions::time_passes).
  const std::vector<PassTime>& pass_times() const;

 private:
  Renderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2m::render
