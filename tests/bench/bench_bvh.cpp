// Benchmarks of the BVH reader (parse throughput from memory) and of forward kinematics over a
// whole clip (joint transforms per second).
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/bvh_reader.h"
#include "engine/kinematics.h"
#include "tests/bench/bench.h"

namespace {

using namespace p2m;

// FILE [--iters N]; returns false (after printing why) on bad arguments.
bool parse_args(const std::vector<std::string>& args, const char* name, int default_iters, std::string* file,
                int* iters) {
  *iters = default_iters;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--iters" && i + 1 < args.size()) {
      *iters = std::max(1, std::atoi(args[++i].c_str()));
    } else if (file->empty()) {
      *file = args[i];
    } else {
      std::fprintf(stderr, "p2m-bench %s: unexpected argument '%s'; expected FILE [--iters N]\n", name,
                   args[i].c_str());
      return false;
    }
  }
  if (file->empty()) std::fprintf(stderr, "p2m-bench %s: missing FILE; expected FILE [--iters N]\n", name);
  return !file->empty();
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

P2M_BENCH_HELP("bvh",
               "Measures the BVH reader alone: engine::parse_bvh on FILE's text, already in memory (no disk,\n"
               "no FK), --iters times (default 10) after one warm-up parse.\n"
               "Prints mb_per_s (file bytes / mean wall time), best_mb_per_s (fastest parse), cpu_mb_per_s\n"
               "(bytes / process CPU time: steadier on a busy machine), bytes and iters.\n"
               "Peer: none in this command; for whole-process loading against `assimp info` see\n"
               "tests/bench/compare_startup.sh.");

int bench_bvh(const std::vector<std::string>& args) {
  std::string file;
  int iters = 0;
  if (!parse_args(args, "bvh", 10, &file, &iters)) return 2;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (!in || text.empty()) {
    std::fprintf(stderr, "p2m-bench bvh: %s: cannot read file\n", file.c_str());
    return 1;
  }
  auto warm = engine::parse_bvh(text, file);
  if (!warm) {
    std::fprintf(stderr, "p2m-bench bvh: %s\n", warm.message().c_str());
    return 1;
  }
  // Wall time is what a user waits; CPU time of this process is steadier on a busy machine.
  double best = 1e300, total = 0;
  const std::clock_t cpu0 = std::clock();
  for (int i = 0; i < iters; ++i) {
    const double t0 = bench::now_s();
    auto clip = engine::parse_bvh(text, file);
    const double dt = bench::now_s() - t0;
    if (!clip) return 1;
    best = std::min(best, dt);
    total += dt;
  }
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::printf(
      "{\"bench\":\"bvh\",\"file\":%s,\"mb_per_s\":%.1f,\"best_mb_per_s\":%.1f,\"cpu_mb_per_s\":%.1f,\"bytes\":%zu,"
      "\"iters\":%d}\n",
      json_string(file).c_str(), text.size() * iters / total / 1e6, text.size() / best / 1e6,
      text.size() * iters / std::max(cpu, 1e-9) / 1e6, text.size(), iters);
  return 0;
}

P2M_BENCH_HELP("fk",
               "Measures forward kinematics: engine::clip_world_positions (world position of every joint in\n"
               "every frame) over the whole clip read from FILE, --iters times (default 5); the file is read\n"
               "once, outside the timing.\n"
               "Prints joints_per_s (joint transforms per second of wall time), frames, joints, iters and a\n"
               "checksum that keeps the work observable.");

int bench_fk(const std::vector<std::string>& args) {
  std::string file;
  int iters = 0;
  if (!parse_args(args, "fk", 5, &file, &iters)) return 2;
  auto clip = engine::read_bvh_file(file);
  if (!clip) {
    std::fprintf(stderr, "p2m-bench fk: %s\n", clip.message().c_str());
    return 1;
  }
  double checksum = 0;
  const double t0 = bench::now_s();
  for (int i = 0; i < iters; ++i) {
    const auto pos = engine::clip_world_positions(clip->skeleton, clip->motion);
    checksum += pos.back().x;  // keeps the work observable
  }
  const double dt = bench::now_s() - t0;
  const double joints = clip->skeleton.joint_count(), frames = clip->motion.frame_count();
  std::printf(
      "{\"bench\":\"fk\",\"file\":%s,\"joints_per_s\":%.0f,\"frames\":%d,\"joints\":%d,\"iters\":%d,\"checksum\":%.3f}"
      "\n",
      json_string(file).c_str(), joints * frames * iters / dt, static_cast<int>(frames), static_cast<int>(joints),
      iters, checksum);
  return 0;
}

}  // namespace

P2M_BENCH("bvh", "FILE [--iters N]   BVH parse throughput from memory (MB/s)", bench_bvh);
P2M_BENCH("fk", "FILE [--iters N]    forward kinematics of a whole BVH clip (joints/s)", bench_fk);
