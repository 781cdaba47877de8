// The studio's pure logic: settings file, playback clock, frame statistics, layout, options.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <iterator>
#include <unistd.h>

#include "app/studio/frame_stats.h"
#include "app/studio/layout.h"
#include "app/studio/options.h"
#include "app/studio/playback.h"
#include "app/studio/settings.h"

using namespace p2m::studio;

namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("p2m_studio_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("settings round trip through the file keeps every field") {
  Settings s;
  s.source_path = "/data/dog.bvh";
  s.target_path = "/data/fox.glb";
  s.add_recent("/a.bvh");
  s.add_recent("/b.glb");
  s.left_width = 333;
  s.bottom_height = 222;
  s.loop = false;
  s.speed = 0.5;
  s.variant = "no-gan";
  s.train_steps = 77;
  s.compute_threads = 3;
  s.batch_size = 4;
  s.source_drop = {"Tail"};
  s.target_ee = {"head=Bip01_Neck2", "tail=BN_Tail_02"};
  const std::string path = temp_path("sub/dir/studio.json");  // the directory is created
  REQUIRE(save_settings(path, s));
  const LoadedSettings r = load_settings(path);
  CHECK(r.warnings.empty());
  CHECK(r.settings.source_path == "/data/dog.bvh");
  CHECK(r.settings.target_path == "/data/fox.glb");
  CHECK(r.settings.recent == std::vector<std::string>{"/b.glb", "/a.bvh"});
  CHECK(r.settings.left_width == 333);
  CHECK(r.settings.bottom_height == 222);
  CHECK(r.settings.loop == false);
  CHECK(r.settings.speed == doctest::Approx(0.5));
  CHECK(r.settings.variant == "no-gan");
  CHECK(r.settings.train_steps == 77);
  CHECK(r.settings.compute_threads == 3);
  CHECK(r.settings.batch_size == 4);
  CHECK(r.settings.source_drop == std::vector<std::string>{"Tail"});
  CHECK(r.settings.target_drop.empty());
  CHECK(r.settings.target_ee == std::vector<std::string>{"head=Bip01_Neck2", "tail=BN_Tail_02"});
  // No temporary file is left beside it (the write is atomic).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) files += e.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE("the settings file is a JSON object a person can read and edit") {
  Settings s;
  s.speed = 2;
  s.add_recent("/x.bvh");
  const std::string path = temp_path("readable.json");
  REQUIRE(save_settings(path, s));
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // One setting a line (indented), in Settings' order, the lists as arrays.
  CHECK(text.rfind("{\n  \"source\": \"\",\n  \"target\": \"\",\n  \"recent\": [\n    \"/x.bvh\"\n  ],", 0) == 0);
  CHECK(text.find("\n  \"speed\": 2.0,\n") != std::string::npos);
  // A hand edit (a comment, a changed value) is read back.
  write_text(path, "// mine\n{\"speed\": 1.5, \"loop\": false}\n");
  const LoadedSettings r = load_settings(path);
  CHECK(r.warnings.empty());
  CHECK(r.settings.speed == doctest::Approx(1.5));
  CHECK_FALSE(r.settings.loop);
  CHECK(r.settings.window_width == Settings{}.window_width);  // absent keys keep their defaults
}

TEST_CASE("a missing settings file gives the defaults") {
  const LoadedSettings r = load_settings(temp_path("never_written.json"));
  CHECK(r.warnings.empty());
  CHECK(r.settings.source_path.empty());
  CHECK(r.settings.window_width == Settings{}.window_width);
}

TEST_CASE("a malformed settings file is one warning with its line, and the defaults") {
  const std::string path = temp_path("broken.json");
  write_text(path, "{\n  \"speed\": 2,\n  \"left_width\": wide\n}\n");
  const LoadedSettings r = load_settings(path);
  REQUIRE(r.warnings.size() == 1);
  CHECK_MESSAGE(r.warnings[0].find("broken.json:3: not a settings file; using the defaults") != std::string::npos, r.warnings[0]);
  CHECK(r.warnings[0].find('\n') == std::string::npos);
  CHECK(r.settings.speed == doctest::Approx(Settings{}.speed));  // nothing of the file is used
  CHECK(r.settings.left_width == Settings{}.left_width);
}

TEST_CASE("settings files that are not an object, empty or absurd are one warning each") {
  for (const char* text : {"[1, 2]", "", "{\"speed\": 1e999}", "\"just a string\"", "{\"speed\": 2"}) {
    const std::string path = temp_path("odd.json");
    write_text(path, text);
    const LoadedSettings r = load_settings(path);
    CHECK_MESSAGE(r.warnings.size() == 1, text);
    CHECK(r.settings.speed == doctest::Approx(Settings{}.speed));
  }
}

TEST_CASE("a bad settings value keeps its default, the others are read, and one warning names it") {
  const std::string path = temp_path("bad_values.json");
  write_text(path, R"({"speed": 9, "left_width": "wide", "train_steps": 12.5, "variant": "best", "source_ee": ["head"],
                      "recent": ["/r.bvh", 3], "loop": "yes", "right_width": 400, "target": "/t.glb"})");
  const LoadedSettings r = load_settings(path);
  REQUIRE(r.warnings.size() == 1);
  const std::string& w = r.warnings[0];
  CHECK(w.find('\n') == std::string::npos);
  for (const char* key : {"'speed' (expected a number in [0.05, 8], found 9)", "'left_width' (expected an integer in [120, 4000], found \"wide\")",
                          "'train_steps'", "'variant'", "'source_ee'", "'recent'", "'loop' (expected true or false"})
    CHECK_MESSAGE(w.find(key) != std::string::npos, key, " not in ", w);
  CHECK(r.settings.speed == doctest::Approx(Settings{}.speed));
  CHECK(r.settings.left_width == Settings{}.left_width);
  CHECK(r.settings.train_steps == Settings{}.train_steps);
  CHECK(r.settings.variant == Settings{}.variant);
  CHECK(r.settings.source_ee.empty());
  CHECK(r.settings.recent.empty());
  CHECK(r.settings.loop == Settings{}.loop);
  CHECK(r.settings.right_width == 400);
  CHECK(r.settings.target_path == "/t.glb");
}

TEST_CASE("an unknown settings key is a warning, not a failure") {
  const std::string path = temp_path("newer.json");
  write_text(path, "{\"future_thing\": 4,\r\n\"speed\": 2}\r\n");  // CRLF too
  const LoadedSettings r = load_settings(path);
  CHECK(r.settings.speed == doctest::Approx(2.0));
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("'future_thing' (unknown, skipped)") != std::string::npos);
}

TEST_CASE("recent files: most recent first, no duplicates, capped") {
  Settings s;
  for (int i = 0; i < 15; ++i) s.add_recent("/f" + std::to_string(i));
  s.add_recent("/f10");
  REQUIRE(s.recent.size() == Settings::kMaxRecent);
  CHECK(s.recent[0] == "/f10");
  CHECK(s.recent[1] == "/f14");
  CHECK(std::count(s.recent.begin(), s.recent.end(), "/f10") == 1);
}

TEST_CASE("the default settings path follows XDG_CONFIG_HOME") {
  const char* old = std::getenv("XDG_CONFIG_HOME");
  const std::string saved = old ? old : "";
  ::setenv("XDG_CONFIG_HOME", "/tmp/xdg_here", 1);
  CHECK(default_settings_path() == "/tmp/xdg_here/p2m-studio/studio.json");
  if (old) ::setenv("XDG_CONFIG_HOME", saved.c_str(), 1);
  else ::unsetenv("XDG_CONFIG_HOME");
}

TEST_CASE("playback advances by speed and wraps when looping") {
  Playback p;
  p.set_clip(10, 10.0);  // 1 s
  p.play();
  p.speed = 2.0;
  p.advance(0.26);  // 0.52 s -> frame 5
  CHECK(p.frame() == 5);
  p.advance(0.3);   // 1.12 s -> wraps to 0.12 s -> frame 1
  CHECK(p.frame() == 1);
  CHECK(p.playing());
}

TEST_CASE("playback without loop stops on the last frame") {
  Playback p;
  p.set_clip(10, 10.0);
  p.loop = false;
  p.play();
  p.advance(5.0);
  CHECK(p.frame() == 9);
  CHECK_FALSE(p.playing());
}

TEST_CASE("frame steps pause and wrap; seeking clamps") {
  Playback p;
  p.set_clip(4, 30.0);
  p.play();
  p.step(-1);
  CHECK_FALSE(p.playing());
  CHECK(p.frame() == 3);
  p.step(2);
  CHECK(p.frame() == 1);
  p.seek_frame(99);
  CHECK(p.frame() == 3);
  p.seek_frame(-5);
  CHECK(p.frame() == 0);
}

TEST_CASE("a one-frame clip never plays") {
  Playback p;
  p.set_clip(1, 30.0);
  p.play();
  CHECK_FALSE(p.playing());
  p.advance(1.0);
  CHECK(p.frame() == 0);
}

TEST_CASE("frame statistics: mean and nearest-rank p95") {
  FrameStats s;
  for (int i = 1; i <= 20; ++i) s.add(i);  // 1..20 ms
  CHECK(s.mean_ms() == doctest::Approx(10.5));
  CHECK(s.percentile_ms(0.95) == doctest::Approx(19.0));  // rank ceil(0.95 * 20) = 19
  CHECK(s.percentile_ms(1.0) == doctest::Approx(20.0));
  FrameStats empty;
  CHECK(empty.percentile_ms(0.95) == 0);
}

TEST_CASE("the layout tiles the window below the menu without overlaps") {
  const float W = 1280, H = 800, menu = 19;
  const Layout l = compute_layout(W, H, menu, 300, 290, 270);
  const Rect all[] = {l.files, l.pairing, l.log, l.viewports, l.inspector, l.timeline, l.training};
  float area = 0;
  for (const Rect& r : all) {
    CHECK(r.x >= 0);
    CHECK(r.y >= menu);
    CHECK(r.x + r.w <= W + 0.01f);
    CHECK(r.y + r.h <= H + 0.01f);
    area += r.w * r.h;
  }
  CHECK(area == doctest::Approx(W * (H - menu)).epsilon(1e-4));  // no gaps, and with the bounds no overlaps
  CHECK(l.viewports.x == doctest::Approx(300));
  CHECK(l.inspector.x + l.inspector.w == doctest::Approx(W));
  CHECK(l.timeline.y == doctest::Approx(H - 270));
}

TEST_CASE("the layout clamps panel sizes to the window") {
  const Layout l = compute_layout(800, 600, 19, 5000, 5000, 5000);
  CHECK(l.files.w == doctest::Approx(800 * 0.35f));
  CHECK(l.viewports.w > 100);
  CHECK(l.timeline.h == doctest::Approx((600 - 19) * 0.5f));
}

TEST_CASE("studio options: files, headless screenshot, training") {
  auto o = parse_studio_options({"a.bvh", "--headless", "--screenshot", "x.png", "b.glb", "--train-steps", "3", "--size", "640x480"});
  REQUIRE(o);
  CHECK(o->files == std::vector<std::string>{"a.bvh", "b.glb"});
  CHECK(o->headless);
  CHECK(o->screenshot == "x.png");
  CHECK(o->train_steps == 3);
  CHECK(o->width == 640);
  CHECK(o->height == 480);
}

TEST_CASE("studio options: each misuse is an error naming the problem") {
  CHECK(parse_studio_options({"--headless"}).message().find("--screenshot") != std::string::npos);
  CHECK(parse_studio_options({"--screenshot", "x.png"}).message().find("--headless") != std::string::npos);
  CHECK(parse_studio_options({"a", "b", "c"}).message().find("too many files") != std::string::npos);
  CHECK(parse_studio_options({"--frames", "zero"}).message().find("--frames") != std::string::npos);
  CHECK(parse_studio_options({"--variant", "best"}).message().find("unknown variant") != std::string::npos);
  CHECK(parse_studio_options({"--size", "10x10"}).message().find("--size") != std::string::npos);
  CHECK(parse_studio_options({"--bogus"}).message().find("--bogus") != std::string::npos);
}

TEST_CASE("studio options: an error is one line naming the option and what it takes") {
  const auto r = parse_studio_options({"--frames", "zero"});
  REQUIRE_FALSE(r);
  CHECK_MESSAGE(r.message() == "--frames: bad value; expected an integer in [1, 100000], found 'zero' (see `p2m-studio --help`)",
                r.message());
  CHECK(parse_studio_options({"--train-steps"}).message().find("--train-steps: missing value") != std::string::npos);
  CHECK(parse_studio_options({"--headless=1"}).message().find("--headless: takes no value") != std::string::npos);
}

TEST_CASE("studio options: --help is generated from the options") {
  auto o = parse_studio_options({"a.bvh", "--help", "--frames", "2"});
  REQUIRE(o);
  CHECK(o->help);
  const std::string help = studio_help();
  CHECK(help.rfind("usage: p2m-studio [FILES...]", 0) == 0);
  for (const char* option : {"--headless", "--screenshot PNG", "--frames N", "--train-steps N", "--exit-after S", "--config PATH",
                             "--size WxH", "--threads K", "--variant V", "--batch N", "--window T"})
    CHECK_MESSAGE(help.find("\n  " + std::string(option)) != std::string::npos, option);
}
