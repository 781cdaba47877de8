// `p2m render`: pictures of one or two clips without a display (OSMesa), as one PNG, numbered
// PNGs for a frame range, or an MP4 through ffmpeg when it is installed.
#if P2M_HAVE_RENDER

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "app/cli_values.h"
#include "app/command.h"
#include "engine/atomic_file.h"
#include "engine/clip_io.h"
#include "engine/gltf_mesh.h"
#include "engine/offscreen/offscreen_renderer.h"
#include "engine/render/scene_builder.h"

namespace p2m::app {
namespace {

using render::ClipTrack;

constexpr PixelSize kMinSize{16, 16};
constexpr int kMaxSize = 8192;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct RenderArgs {
  std::string input, target, out, animation, target_animation, mesh, target_mesh;
  std::string size = "1280x720";
  std::optional<int> frame;
  std::string frames;  // A:B
  std::string show;    // empty: mesh and bones where there is a mesh
  int ghosts = 0;
  bool true_scale = false;
};

// "A:B" with 0 <= A <= B; the clip's length is checked once it is read.
std::optional<std::pair<int, int>> parse_range(const std::string& v) {
  int x = 0, y = 0;
  char tail = 0;
  if (std::sscanf(v.c_str(), "%d:%d%c", &x, &y, &tail) != 2 || x < 0 || y < x) return std::nullopt;
  return std::pair{x, y};
}

// --frame N or --frames A:B (inclusive), checked against the source clip.
Status frames_in_clip(const RenderArgs& a, int frame_count, int* first, int* last) {
  const std::string range = "0.." + std::to_string(frame_count - 1);
  if (!a.frames.empty()) {
    const auto r = parse_range(a.frames);
    if (!r || r->second >= frame_count)
      return Status::error(format_error("--frames", 0, "bad frame range", "A:B with A <= B in " + range, "'" + a.frames + "'"));
    *first = r->first;
    *last = r->second;
    return Status::ok();
  }
  const int n = a.frame.value_or(0);
  if (n >= frame_count)
    return Status::error(format_error("--frame", 0, "bad value", "an integer in [0, " + std::to_string(frame_count - 1) + "]",
                                      "'" + std::to_string(n) + "'"));
  *first = *last = n;
  return Status::ok();
}

// out.png -> out_0012.png
std::string numbered(const std::string& out, int frame) {
  const std::filesystem::path p(out);
  char num[16];
  std::snprintf(num, sizeof num, "_%04d", frame);
  return (p.parent_path() / (p.stem().string() + num + p.extension().string())).string();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool is_gltf(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  return ext == ".gltf" || ext == ".glb";
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "p2m: warning: %s\n", w.c_str());
}

struct Show {
  bool mesh = true, bones = true;
};
// mesh,bones | mesh | bones (in any order)
std::optional<Show> parse_show(const std::string& v) {
  Show show{false, false};
  size_t at = 0;
  while (at <= v.size()) {
    const size_t comma = std::min(v.find(',', at), v.size());
    const std::string item = v.substr(at, comma - at);
    if (item == "mesh") show.mesh = true;
    else if (item == "bones") show.bones = true;
    else return std::nullopt;
    at = comma + 1;
  }
  return show;
}

// The mesh for clip `i`: the explicit --mesh/--target-mesh file (its skeleton must be the clip's),
// else the clip's own glTF file when it has a skinned mesh. Null when there is none.
Result<std::shared_ptr<const engine::SkinnedMesh>> mesh_for(const std::string& mesh_path, const std::string& clip_path) {
  const bool explicit_mesh = !mesh_path.empty();
  if (!explicit_mesh && !is_gltf(clip_path)) return std::shared_ptr<const engine::SkinnedMesh>();
  const std::string path = explicit_mesh ? mesh_path : clip_path;
  auto mesh = engine::read_gltf_mesh(path);
  if (!mesh) {
    if (explicit_mesh) return mesh.status();
    // A skeleton-only glTF is fine: it is drawn as bones.
    if (mesh.message().find("no skinned mesh") == std::string::npos) print_warnings({"mesh not drawn: " + mesh.message()});
    return std::shared_ptr<const engine::SkinnedMesh>();
  }
  print_warnings(mesh.warnings);
  return std::shared_ptr<const engine::SkinnedMesh>(std::make_shared<engine::SkinnedMesh>(std::move(*mesh)));
}

bool have_ffmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

struct Job {
  std::vector<const ClipTrack*> tracks;
  render::Layout layout;
  render::SceneOptions options;
  render::Camera camera;
  double fps = 30;
  int first = 0, last = 0;
  bool numbered = false;  // --frames: out_0001.png ...
};

render::Scene scene_at(const Job& job, int frame) {
  std::vector<render::TrackView> views;
  const double t = frame / job.fps;
  for (size_t i = 0; i < job.tracks.size(); ++i) {
    const int f = i == 0 ? frame : render::frame_at_time(*job.tracks[i], t);
    views.push_back({job.tracks[i], f, job.layout.offsets[i], render::track_colour(static_cast<int>(i))});
  }
  return render::build_scene(views, job.options);
}

int run_png(const Job& job, offscreen::OffscreenRenderer& r, const std::string& out) {
  std::vector<std::string> written;
  for (int f = job.first; f <= job.last; ++f) {
    auto image = r.render(scene_at(job, f), job.camera);
    const std::string path = job.numbered ? numbered(out, f) : out;
    Status s = image ? render::write_png(path, *image) : image.status();
    if (!s) {
      for (const std::string& w : written) std::remove(w.c_str());  // no partial output
      return report_error(s.message());
    }
    written.push_back(path);
  }
  std::printf("%s\n", !job.numbered ? out.c_str() : (numbered(out, job.first) + " .. " + numbered(out, job.last)).c_str());
  return 0;
}

int run_mp4(const Job& job, offscreen::OffscreenRenderer& r, const std::string& out) {
  if (!have_ffmpeg()) return report_error(format_error(out, 0, "cannot write MP4", "ffmpeg on the PATH", "none"));
  char fps[32];
  // 1 / 0.016667 s is 60 fps, not 59.9988: near-integer rates are written as integers.
  const double rounded = std::round(job.fps);
  std::snprintf(fps, sizeof fps, "%.6g", std::abs(job.fps - rounded) < 1e-2 ? rounded : job.fps);
  const Status status = engine::write_file_atomically(out, [&](const std::string& tmp) {
    // `-f mp4` names the container, since the temporary file's name does not end in .mp4.
    const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgba -s " + std::to_string(r.width()) + "x" +
                            std::to_string(r.height()) + " -r " + fps +
                            " -i - -vf " + shell_quote("pad=ceil(iw/2)*2:ceil(ih/2)*2") + " -c:v libx264 -pix_fmt yuv420p -movflags +faststart -f mp4 " +
                            shell_quote(tmp);
    std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg must give an error, not kill us
    FILE* pipe = ::popen(cmd.c_str(), "w");
    if (!pipe) return Status::error(format_error(out, 0, "cannot start ffmpeg", "a runnable ffmpeg", cmd));
    Status s;
    for (int f = job.first; f <= job.last && s; ++f) {
      auto image = r.render(scene_at(job, f), job.camera);
      if (!image) {
        s = image.status();
        break;
      }
      if (std::fwrite(image->rgba.data(), 1, image->rgba.size(), pipe) != image->rgba.size())
        s = Status::error(format_error(out, 0, "ffmpeg stopped reading frames", "an MP4 encoder", "a broken pipe at frame " + std::to_string(f)));
    }
    const int rc = ::pclose(pipe);
    if (s && rc != 0) s = Status::error(format_error(out, 0, "ffmpeg failed", "exit status 0", std::to_string(rc)));
    return s;
  });
  if (!status) return report_error(status.message());
  std::printf("%s\n", out.c_str());
  return 0;
}

int run_render(const RenderArgs& a) {
  const std::string& out = a.out;
  const std::string ext = lower(std::filesystem::path(out).extension().string());
  if (ext != ".png" && ext != ".mp4")
    return report_error(format_error(out, 0, "unsupported output type", ".png or .mp4", "'" + ext + "'"));
  const PixelSize size = *parse_pixel_size(a.size, kMinSize, kMaxSize);  // checked when parsed
  render::SceneOptions options;
  options.ghost_every = a.ghosts;
  const render::DisplayScale scale = a.true_scale ? render::DisplayScale::kTrueScale : render::DisplayScale::kCommonHeight;

  std::vector<engine::Clip> clips;
  std::vector<std::string> paths = {a.input};
  if (!a.target.empty()) paths.push_back(a.target);
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string& p = paths[i];
    engine::LoadOptions lo;
    lo.gltf_animation = i == 0 ? a.animation : a.target_animation;
    auto clip = engine::load_clip(p, lo);
    if (!clip) return report_error(clip.message());
    clips.push_back(std::move(*clip));
  }
  if (!a.show.empty()) {
    const Show show = *parse_show(a.show);  // checked when parsed
    options.mesh = show.mesh;
    options.bones = show.bones;
  }
  if (!a.target_mesh.empty() && a.target.empty())
    return report_error(format_error("render", 0, "--target-mesh without --target", "--target CLIP --target-mesh MESH.glb"));
  std::vector<ClipTrack> tracks;
  bool any_mesh = false;
  for (size_t i = 0; i < clips.size(); ++i) {
    std::shared_ptr<const engine::SkinnedMesh> mesh;
    if (options.mesh) {
      auto m = mesh_for(i == 0 ? a.mesh : a.target_mesh, paths[i]);
      if (!m) return report_error(m.message());
      mesh = *m;
    }
    // A clip moving a glTF's mesh is +Y up like the mesh; otherwise the clip's own up (glTF clips state
    // +Y), else the analysis' guess.
    const std::optional<engine::UpAxis> known_up = mesh ? std::optional(engine::UpAxis::Y) : std::nullopt;
    auto t = render::make_clip_track(clips[i], scale, known_up);
    if (!t) return report_error(t.message());
    {
      if (mesh) {
        if (Status s = render::attach_mesh(*t, clips[i], mesh); !s) return report_error(s.message());
        any_mesh = true;
      }
    }
    tracks.push_back(std::move(*t));
  }
  if (!a.show.empty() && options.mesh && !any_mesh)
    return report_error(format_error("--show", 0, "no clip has a mesh to show", "a glTF clip with a skinned mesh, or --mesh/--target-mesh", "none"));
  // A diagonal walk is turned to run across the picture (one yaw for all tracks: they stay parallel).
  std::vector<ClipTrack*> to_align;
  for (ClipTrack& t : tracks) to_align.push_back(&t);
  render::align_to_motion(to_align);
  Job job;
  job.options = options;
  job.fps = tracks[0].fps;
  if (Status s = frames_in_clip(a, tracks[0].frame_count, &job.first, &job.last); !s) return report_error(s.message());
  job.numbered = !a.frames.empty();
  std::vector<render::TrackSpan> spans;
  for (size_t i = 0; i < tracks.size(); ++i) {
    job.tracks.push_back(&tracks[i]);
    int lo = job.first, hi = job.last;
    if (i > 0) {  // the target plays at the same time, looping: cover every frame it will show
      lo = hi = render::frame_at_time(tracks[i], job.first / job.fps);
      for (int f = job.first; f <= job.last; ++f) {
        const int g = render::frame_at_time(tracks[i], f / job.fps);
        lo = std::min(lo, g);
        hi = std::max(hi, g);
      }
    }
    spans.push_back({&tracks[i], lo, hi});
  }
  job.layout = render::layout_side_by_side(spans, options);
  job.options.stage = job.layout.stage;
  job.camera.frame(job.layout.view, static_cast<float>(size.width) / static_cast<float>(size.height));

  auto r = offscreen::OffscreenRenderer::create(size.width, size.height);
  if (!r) return report_error(r.message());
  return ext == ".mp4" ? run_mp4(job, *r, out) : run_png(job, *r, out);
}

CommandRun declare_render(CLI::App& cli) {
  auto a = std::make_shared<RenderArgs>();
  cli.add_option("--input", a->input, "source clip (.bvh, .gltf, .glb)")->type_name("CLIP")->required();
  cli.add_option("--target", a->target, "target clip drawn beside it")->type_name("CLIP");
  auto* frame = cli.add_option("--frame", a->frame, "source frame to draw (default 0; not with --frames)")->type_name("N")->check(integer_in(0, 1 << 30));
  cli.add_option("--frames", a->frames, "A:B inclusive range: numbered PNGs or one MP4")
      ->type_name("A:B")->check(valid_if([](const std::string& v) { return parse_range(v).has_value(); }, "A:B with 0 <= A <= B", "bad frame range"))
      ->excludes(frame);
  cli.add_option("--out", a->out, "output .png or .mp4")->type_name("FILE")->required();
  cli.add_option("--size", a->size, "WxH in pixels (default 1280x720)")->type_name("WxH")->check(pixel_size(kMinSize, kMaxSize));
  cli.add_option("--ghosts", a->ghosts, "pale poses every N frames within +-1 s (default 0: none)")
      ->type_name("N")->check(integer_in(0, 100000));
  cli.add_flag("--true-scale", a->true_scale, "keep real sizes (metres) instead of a common height");
  cli.add_option("--animation", a->animation, "glTF input: which animation ('rest pose' for the rest; default the first)")
      ->type_name("NAME");
  cli.add_option("--target-animation", a->target_animation, "glTF target: which animation")->type_name("NAME");
  cli.add_option("--show", a->show, "mesh,bones (default), mesh or bones")
      ->type_name("WHAT")->check(valid_if([](const std::string& v) { return parse_show(v).has_value(); }, "mesh, bones or mesh,bones"));
  cli.add_option("--mesh", a->mesh, "glTF/GLB whose skinned mesh the input clip moves")->type_name("M.glb");
  cli.add_option("--target-mesh", a->target_mesh, "glTF/GLB whose skinned mesh the target clip moves")->type_name("M.glb");
  return [a] { return run_render(*a); };
}

const CommandRegistrar kRegistrar({
    "render",
    "render clips offscreen to PNG (one frame or a numbered range) or MP4",
    "p2m render --input CLIP [--target CLIP] [--frame N | --frames A:B] --out FILE.png|FILE.mp4 [--size WxH]\n"
    "           [--ghosts N] [--true-scale] [--show mesh,bones|mesh|bones] [--mesh M.glb] [--target-mesh M.glb]\n"
    "           [--animation NAME] [--target-animation NAME]",
    "Draws the source (blue) and the target (orange) side by side on a ground grid, with root\n"
    "trajectories (+-1 s; past dim, future bright) and foot contacts (yellow foot and footprint).\n"
    "The target plays at the source's time, looping. Each skeleton is scaled to a common height\n"
    "unless --true-scale (metres). --frames A:B renders frames A to B inclusive: with a .png OUT\n"
    "it writes OUT with the frame number before the extension (out_0001.png, out_0002.png, ...);\n"
    "with a .mp4 OUT it encodes one video at the source's fps through ffmpeg (needs ffmpeg).\n"
    "A glTF/GLB clip with a skinned mesh is drawn as its mesh moving, bones showing through;\n"
    "--target-mesh puts a glTF's mesh on a target clip of the same skeleton (e.g. a retargeted\n"
    "BVH written on the Fox's skeleton: joint names and count must match). --show picks what\n"
    "is drawn (default: mesh and bones where there is a mesh).\n"
    "Default: --frame 0, --size 1280x720. On failure no output file is left behind.",
    &declare_render,
});

}  // namespace
}  // namespace p2m::app

#endif  // P2M_HAVE_RENDER
