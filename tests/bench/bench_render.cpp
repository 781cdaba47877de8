// p2m-bench render: one 1280x720 offscreen frame of two skeletons (MANN dog, Truebones
// chicken) with trajectories and contacts on llvmpipe; prints ms_per_frame (scene build +
// draw + read back) as one JSON line, with the time of each of those steps and the CPU time.
// --mesh FILE.glb puts that glTF's first animation, drawn as its skinned mesh with the bones
// showing through, in the source's place.
#if P2M_RENDER_AVAILABLE && P2M_OFFSCREEN_AVAILABLE

#include <glad/gl.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "engine/clip_io.h"
#include "engine/gltf_mesh.h"
#include "engine/offscreen/offscreen_renderer.h"
#include "engine/render/gl_loader.h"
#include "engine/render/scene_builder.h"
#include "tests/bench/bench.h"

namespace {

using namespace p2m;

// The shared data beside the checkout (../shared/data), found from this file's own path.
std::string shared_data_dir() {
  std::string here = __FILE__;
  const std::string tail = "/tests/bench/bench_render.cpp";
  if (here.size() > tail.size() && here.compare(here.size() - tail.size(), tail.size(), tail) == 0)
    return here.substr(0, here.size() - tail.size()) + "/../shared/data";
  return "../shared/data";
}

P2M_BENCH_HELP("render",
               "Measures offscreen rendering on llvmpipe (OSMesa): one 1280x720 frame of two skeletons (the\n"
               "MANN dog D1_010_KAN01_002 and the Truebones chicken, or --source/--target CLIP) side by side\n"
               "with trajectories and contacts: scene build + draw + read back, --frames 30 frames after the\n"
               "warm-up, --msaa S samples (default: the renderer's), --lod 0 to draw every mesh triangle (default\n"
               "1: levels of detail, engine/render/mesh_lod.h), --lod-async 1 to build them on a worker as the studio\n"
               "does (the mesh drawn whole until then). --passes 1 times each pass of the renderer\n"
               "instead (glFinish after each, so frames get slower) and prints their mean CPU ms as \"passes\".\n"
               "Prints first_frame_ms (the first frame with the mesh, after one without it: its upload, and its\n"
               "levels of detail unless --lod-async), ms_per_frame (mean wall), ms_median, ms_best, ms_worst,\n"
               "the mean wall time of each step\n"
               "(build_ms: the Scene on the CPU; draw_ms: the GL calls, where llvmpipe shades vertices and\n"
               "bins triangles; finish_ms: glFinish, its rasterizer threads; read_ms: the copy out),\n"
               "cpu_ms_per_frame (process CPU, all threads: on a shared machine it tells load from work),\n"
               "main_cpu_ms (the calling thread's part of it), mesh_triangles (drawn per frame, mean; of\n"
               "mesh_triangles_full), lod (on, or why not) and the GL renderer string.");

int bench_render(const std::vector<std::string>& args) {
  std::string source = shared_data_dir() + "/dog/D1_010_KAN01_002.bvh";
  std::string target = shared_data_dir() + "/zoo/truebones_Chicken_Walk.bvh";
  std::string mesh_path;
  int frames = 30, width = 1280, height = 720;
  render::RendererOptions ropt;
  for (size_t i = 0; i + 1 < args.size(); i += 2) {
    if (args[i] == "--frames") frames = std::max(1, std::atoi(args[i + 1].c_str()));
    if (args[i] == "--msaa") ropt.msaa_samples = std::atoi(args[i + 1].c_str());
    if (args[i] == "--source") source = args[i + 1];
    if (args[i] == "--target") target = args[i + 1];
    if (args[i] == "--mesh") mesh_path = args[i + 1];
    if (args[i] == "--lod") ropt.mesh_lod = std::atoi(args[i + 1].c_str()) != 0;
    if (args[i] == "--lod-async") ropt.mesh_lod_async = std::atoi(args[i + 1].c_str()) != 0;
    if (args[i] == "--passes") ropt.time_passes = std::atoi(args[i + 1].c_str()) != 0;
  }
  if (!mesh_path.empty()) source = mesh_path;
  std::shared_ptr<const engine::SkinnedMesh> mesh;
  if (!mesh_path.empty()) {
    auto m = engine::read_gltf_mesh(mesh_path);
    if (!m) return std::fprintf(stderr, "p2m-bench: %s\n", m.message().c_str()), 1;
    mesh = std::make_shared<engine::SkinnedMesh>(std::move(*m));
  }
  std::vector<render::ClipTrack> tracks;
  for (const std::string& p : {source, target}) {
    auto clip = engine::load_clip(p);
    if (!clip) return std::fprintf(stderr, "p2m-bench: %s\n", clip.message().c_str()), 1;
    const bool with_mesh = mesh && tracks.empty();
    auto t = with_mesh ? render::make_clip_track(*clip, render::DisplayScale::kCommonHeight, engine::UpAxis::Y)
                       : render::make_clip_track(*clip);
    if (!t) return std::fprintf(stderr, "p2m-bench: %s\n", t.message().c_str()), 1;
    if (with_mesh)
      if (Status s = render::attach_mesh(*t, *clip, mesh); !s) return std::fprintf(stderr, "p2m-bench: %s\n", s.message().c_str()), 1;
    tracks.push_back(std::move(*t));
  }
  auto r = offscreen::OffscreenRenderer::create(width, height, ropt);
  if (!r) return std::fprintf(stderr, "p2m-bench: %s\n", r.message().c_str()), 1;
  render::SceneOptions options;
  const render::Layout layout =
      render::layout_side_by_side({{&tracks[0], 0, tracks[0].frame_count - 1}, {&tracks[1], 0, tracks[1].frame_count - 1}}, options);
  options.stage = layout.stage;
  render::Camera camera;
  camera.frame(layout.view, static_cast<float>(width) / height);
  struct Times {
    double build = 0, draw = 0, finish = 0, read = 0;
    long long mesh_triangles = 0;
    std::vector<render::PassTime> passes;  // summed over frames, in the renderer's order
  };
  // OffscreenRenderer::render's steps one by one, so each can be timed.
  const auto frame = [&](int i, Times& t) -> Status {
    const double t0 = bench::now_s();
    const int f = i % tracks[0].frame_count;
    const render::Scene s = render::build_scene(
        {{&tracks[0], f, layout.offsets[0], render::track_colour(0)},
         {&tracks[1], render::frame_at_time(tracks[1], f / tracks[0].fps), layout.offsets[1], render::track_colour(1)}},
        options);
    const double t1 = bench::now_s();
    if (Status st = r->context().make_current(); !st) return st;
    if (Status st = r->renderer().draw(s, camera, width, height); !st) return st;
    const double t2 = bench::now_s();
    glFinish();
    const double t3 = bench::now_s();
    const std::vector<std::uint8_t> rgba = r->context().read_rgba();
    const double t4 = bench::now_s();
    if (rgba.size() != static_cast<size_t>(width) * height * 4) return Status::error("p2m-bench: short read back");
    t.build += t1 - t0;
    t.draw += t2 - t1;
    t.finish += t3 - t2;
    t.read += t4 - t3;
    t.mesh_triangles += r->renderer().mesh_triangles_drawn();
    for (const render::PassTime& p : r->renderer().pass_times()) {
      auto it = std::find_if(t.passes.begin(), t.passes.end(), [&](const render::PassTime& q) { return q.name == p.name; });
      if (it == t.passes.end()) t.passes.push_back(p);
      else it->cpu_ms += p.cpu_ms, it->caller_ms += p.caller_ms;
    }
    return Status::ok();
  };
  // Warm-up: a frame without the mesh (the renderer's first frame, its one-time costs), then the first
  // with it, timed: what a mesh costs when it appears in a running view (its upload, and its levels of
  // detail unless --lod-async).
  Times times;
  options.mesh = false;
  if (Status warm = frame(0, times); !warm) return std::fprintf(stderr, "p2m-bench: %s\n", warm.message().c_str()), 1;
  options.mesh = true;
  const double first0 = bench::now_s();
  if (Status warm = frame(0, times); !warm) return std::fprintf(stderr, "p2m-bench: %s\n", warm.message().c_str()), 1;
  const double first_frame = bench::now_s() - first0;
  times = {};
  std::vector<double> walls;
  const double cpu0 = bench::cpu_s(), main_cpu0 = bench::thread_cpu_s();
  for (int i = 0; i < frames; ++i) {
    const double t0 = bench::now_s();
    const Status st = frame(i + 1, times);
    walls.push_back(bench::now_s() - t0);
    if (!st) return std::fprintf(stderr, "p2m-bench: %s\n", st.message().c_str()), 1;
  }
  const double cpu = bench::cpu_s() - cpu0, main_cpu = bench::thread_cpu_s() - main_cpu0;
  double total = 0;
  for (double w : walls) total += w;
  std::sort(walls.begin(), walls.end());
  const double ms = 1e3 / frames;
  long long full_triangles = 0;
  if (mesh)
    for (const engine::MeshPrimitive& p : mesh->primitives) full_triangles += static_cast<long long>(p.indices.size() / 3);
  const Status& lod_status = r->renderer().mesh_lod_status();
  std::string lod = lod_status ? std::string("on") : lod_status.message();
  std::replace_if(lod.begin(), lod.end(), [](char c) { return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 32; }, '\'');
  std::string passes;
  for (const render::PassTime& p : times.passes) {
    char item[160];
    std::snprintf(item, sizeof item, "%s\"%s\":{\"cpu_ms\":%.3f,\"caller_ms\":%.3f}", passes.empty() ? "" : ",", p.name.c_str(),
                  p.cpu_ms / frames, p.caller_ms / frames);
    passes += item;
  }
  std::printf("{\"bench\":\"render\",\"width\":%d,\"height\":%d,\"skeletons\":2,\"mesh\":\"%s\",\"mesh_vertices\":%d,"
              "\"mesh_primitives\":%d,\"msaa\":%d,\"frames\":%d,\"first_frame_ms\":%.3f,\"ms_per_frame\":%.3f,\"ms_median\":%.3f,"
              "\"ms_best\":%.3f,\"ms_worst\":%.3f,"
              "\"build_ms\":%.3f,\"draw_ms\":%.3f,\"finish_ms\":%.3f,\"read_ms\":%.3f,\"cpu_ms_per_frame\":%.3f,"
              "\"main_cpu_ms\":%.3f,\"mesh_triangles\":%lld,\"mesh_triangles_full\":%lld,\"lod\":\"%s\",%s%s%s\"gl\":\"%s\"}\n",
              width, height, mesh_path.c_str(), mesh ? mesh->vertex_count() : 0, mesh ? int(mesh->primitives.size()) : 0,
              r->renderer().msaa_samples(), frames, 1e3 * first_frame, total * ms, 1e3 * walls[walls.size() / 2], 1e3 * walls.front(),
              1e3 * walls.back(),
              times.build * ms, times.draw * ms, times.finish * ms, times.read * ms, cpu * ms, main_cpu * ms,
              times.mesh_triangles / frames, full_triangles, lod.c_str(),
              passes.empty() ? "" : "\"passes\":{", passes.c_str(), passes.empty() ? "" : "},", render::gl_description().c_str());
  return 0;
}

P2M_BENCH("render", "[--frames N] [--msaa S] [--lod 0|1] [--lod-async 0|1] [--passes 0|1] [--source CLIP] [--target CLIP] [--mesh GLB]: ms per 1280x720 offscreen frame, 2 skeletons (one as its skinned mesh with --mesh)", bench_render);

}  // namespace

#endif
