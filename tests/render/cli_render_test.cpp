// `p2m render` end to end: one PNG of the requested size, numbered PNGs for a range, an MP4
// when ffmpeg is installed, and one-line errors that leave no output file behind.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "tests/test_paths.h"

namespace fs = std::filesystem;
using p2m::test::binary;
using p2m::test::shared_data;

namespace {

// One folder per process: ctest runs each test case as its own process, in parallel, and they
// would otherwise read each other's stderr.txt and temporary files.
std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(P2M_BINARY_DIR) / "render-cli-test" / std::to_string(::getpid());
  fs::create_directories(dir);
  return (dir / name).string();
}

// Runs p2m with `args`, stderr captured into `err`; returns the exit status.
int p2m_run(const std::string& args, std::string* err = nullptr) {
  const std::string err_path = scratch("stderr.txt");
  const int rc = std::system((binary("p2m") + " render " + args + " >/dev/null 2>" + err_path).c_str());
  if (err) {
    std::ifstream in(err_path);
    err->assign(std::istreambuf_iterator<char>(in), {});
  }
  return rc;
}

std::pair<int, int> png_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  const auto be32 = [&](int at) { return (h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3]; };
  return in ? std::pair{be32(16), be32(20)} : std::pair{0, 0};
}

const std::string kDog = shared_data("dog/D1_010_KAN01_002.bvh");
const std::string kFox = shared_data("gltf/Fox.glb");

}  // namespace

TEST_CASE("p2m render writes one PNG of the requested size") {
  const std::string out = scratch("one.png");
  fs::remove(out);
  REQUIRE(p2m_run("--input " + kDog + " --target " + kFox + " --frame 12 --size 200x150 --out " + out) == 0);
  CHECK(png_size(out) == std::pair{200, 150});
}

TEST_CASE("p2m render --frames A:B writes numbered PNGs, A to B inclusive") {
  for (int f : {2, 3, 4, 5}) fs::remove(scratch("seq_000" + std::to_string(f) + ".png"));
  REQUIRE(p2m_run("--input " + kDog + " --frames 3:4 --size 64x48 --out " + scratch("seq.png")) == 0);
  CHECK_FALSE(fs::exists(scratch("seq_0002.png")));
  CHECK(png_size(scratch("seq_0003.png")) == std::pair{64, 48});
  CHECK(png_size(scratch("seq_0004.png")) == std::pair{64, 48});
  CHECK_FALSE(fs::exists(scratch("seq_0005.png")));
  CHECK_FALSE(fs::exists(scratch("seq.png")));
}

TEST_CASE("p2m render fails with one line and no file for a frame out of range or a bad size") {
  const std::string out = scratch("bad.png");
  fs::remove(out);
  std::string err;
  CHECK(p2m_run("--input " + kDog + " --frame 155 --out " + out, &err) != 0);
  CHECK(err.find("p2m: --frame: bad value; expected an integer in [0, 154]") == 0);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK(p2m_run("--input " + kDog + " --size 12x-4 --out " + out, &err) != 0);
  CHECK(err.find("--size") != std::string::npos);
  CHECK(p2m_run("--input " + kDog + " --frames 9:3 --out " + out, &err) != 0);
  CHECK(err.find("bad frame range") != std::string::npos);
  CHECK(p2m_run("--input " + scratch("missing.bvh") + " --out " + out, &err) != 0);
  CHECK(err.find("missing.bvh") != std::string::npos);
  CHECK(p2m_run("--input " + kDog + " --out " + scratch("bad.jpg"), &err) != 0);
  CHECK(err.find("unsupported output type") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(scratch("bad.jpg")));
}

TEST_CASE("p2m render --out x.mp4 encodes a video when ffmpeg is installed") {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    MESSAGE("ffmpeg not installed: MP4 output not tested");
    return;
  }
  const std::string out = scratch("clip.mp4");
  fs::remove(out);
  REQUIRE(p2m_run("--input " + kDog + " --frames 0:9 --size 96x64 --out " + out) == 0);
  REQUIRE(fs::exists(out));
  CHECK(fs::file_size(out) > 100);
  std::ifstream in(out, std::ios::binary);
  char box[8] = {};
  in.read(box, 8);
  CHECK(std::string(box + 4, 4) == "ftyp");  // an MP4 starts with its ftyp box
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("p2m render --target-mesh refuses a target whose skeleton is not the mesh's, leaving no file") {
  const std::string out = scratch("wrong_mesh.png");
  fs::remove(out);
  std::string err;
  CHECK(p2m_run("--input " + kDog + " --target " + kDog + " --target-mesh " + kFox + " --size 64x48 --out " + out, &err) != 0);
  CHECK_FALSE(fs::exists(out));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_MESSAGE(err.find("skeleton does not match the mesh of " + kFox + "; expected 24 joints (the mesh's skin), found 27") != std::string::npos, err);
}

TEST_CASE("p2m render --show: bad values and a mesh request without any mesh fail in one line") {
  std::string err;
  CHECK(p2m_run("--input " + kDog + " --show skin --size 64x48 --out " + scratch("show.png"), &err) != 0);
  CHECK_MESSAGE(err.find("--show: bad value; expected mesh, bones or mesh,bones, found 'skin'") != std::string::npos, err);
  CHECK(p2m_run("--input " + kDog + " --show mesh --size 64x48 --out " + scratch("show.png"), &err) != 0);
  CHECK_MESSAGE(err.find("no clip has a mesh to show") != std::string::npos, err);
  CHECK_FALSE(fs::exists(scratch("show.png")));
}

TEST_CASE("p2m render draws a Fox BVH with the Fox's mesh (--target-mesh), and --show bones drops it") {
  // A BVH on the Fox's skeleton (what a retarget writes), made here with p2m convert.
  const std::string bvh = scratch("fox_walk.bvh");
  REQUIRE(std::system((binary("p2m") + " convert " + kFox + " " + bvh + " --animation Walk >/dev/null 2>&1").c_str()) == 0);
  const std::string with_mesh = scratch("fox_mesh.png"), bones = scratch("fox_bones.png");
  REQUIRE(p2m_run("--input " + kDog + " --target " + bvh + " --target-mesh " + kFox + " --size 160x120 --out " + with_mesh) == 0);
  REQUIRE(p2m_run("--input " + kDog + " --target " + bvh + " --target-mesh " + kFox + " --show bones --size 160x120 --out " + bones) == 0);
  CHECK(png_size(with_mesh) == std::pair{160, 120});
  // The mesh changes the picture (same layout: only bones differ from bones-only otherwise).
  std::ifstream a(with_mesh, std::ios::binary), b(bones, std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  CHECK(sa != sb);
}
