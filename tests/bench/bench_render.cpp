// p2m-bench render: one 1280x720 offscreen frame of two skeletons (MANN dog, Truebones
// chicken) with trajectories and contacts on llvmpipe; prints ms_per_frame (scene build +
// draw + read back) as one JSON line. --mesh FILE.glb puts that glTF's first animation, drawn
// as its skinned mesh with the bones showing through, in the source's place.
#if P2M_RENDER_AVAILABLE && P2M_OFFSCREEN_AVAILABLE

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
               "with trajectories and contacts: scene build + draw + read back, --frames 30 frames after one\n"
               "warm-up, --msaa S samples (default: the renderer's).\n"
               "Prints ms_per_frame (mean wall), ms_best and the GL renderer string.");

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
  const auto frame = [&](int i) {
    const int f = i % tracks[0].frame_count;
    const render::Scene s = render::build_scene(
        {{&tracks[0], f, layout.offsets[0], render::track_colour(0)},
         {&tracks[1], render::frame_at_time(tracks[1], f / tracks[0].fps), layout.offsets[1], render::track_colour(1)}},
        options);
    return r->render(s, camera);
  };
  if (auto warm = frame(0); !warm) return std::fprintf(stderr, "p2m-bench: %s\n", warm.message().c_str()), 1;
  double best = 1e30, total = 0;
  for (int i = 0; i < frames; ++i) {
    const double t0 = bench::now_s();
    auto image = frame(i + 1);
    const double dt = bench::now_s() - t0;
    if (!image) return std::fprintf(stderr, "p2m-bench: %s\n", image.message().c_str()), 1;
    best = std::min(best, dt);
    total += dt;
  }
  std::printf("{\"bench\":\"render\",\"width\":%d,\"height\":%d,\"skeletons\":2,\"mesh\":\"%s\",\"mesh_vertices\":%d,"
              "\"mesh_primitives\":%d,\"msaa\":%d,\"frames\":%d,\"ms_per_frame\":%.3f,\"ms_best\":%.3f,\"gl\":\"%s\"}\n",
              width, height, mesh_path.c_str(), mesh ? mesh->vertex_count() : 0, mesh ? int(mesh->primitives.size()) : 0,
              r->renderer().msaa_samples(), frames, 1e3 * total / frames, 1e3 * best, render::gl_description().c_str());
  return 0;
}

P2M_BENCH("render", "[--frames N] [--msaa S] [--source CLIP] [--target CLIP] [--mesh GLB]: ms per 1280x720 offscreen frame, 2 skeletons (one as its skinned mesh with --mesh)", bench_render);

}  // namespace

#endif
