// BVH fixtures (tests/data/bvh, written by make_fixtures.py): every bad file fails with its own
// message at its own line; the good ones, odd as they are, read like the minimal file.
#include <doctest/doctest.h>

#include <filesystem>
#include <set>

#include "engine/bvh_reader.h"
#include "tests/test_paths.h"

using namespace p2m::engine;

namespace {

struct BadFixture {
  const char* file;
  int line;  // 0: the message has no line number
  const char* message;
};

// The line each failure points at (see the numbered BASE in make_fixtures.py) and the words.
const BadFixture kBad[] = {
    {"bad_empty.bvh", 1, "empty file; expected HIERARCHY, found end of file"},
    {"bad_binary.bvh", 1, "binary data in a BVH file; expected text, found byte 0x00"},
    {"bad_not_bvh.bvh", 1, "not a BVH file; expected HIERARCHY, found 'hello'"},
    {"bad_missing_root.bvh", 2, "missing ROOT; expected ROOT, found 'JOINT'"},
    {"bad_missing_open_brace.bvh", 7, "missing '{' after 'Leg'; expected '{', found 'OFFSET'"},
    {"bad_unclosed_brace.bvh", 15, "joint 'Hips' opened at line 2 is not closed; expected '}', found 'MOTION'"},
    {"bad_extra_brace.bvh", 16, "unexpected token after the hierarchy; expected MOTION, found '}'"},
    {"bad_eof_in_hierarchy.bvh", 10, "joint 'Leg' opened at line 6 is not closed; expected '}', found end of file"},
    {"bad_duplicate_name.bvh", 6, "duplicate joint name 'Hips' (first at line 2); expected unique joint names"},
    {"bad_no_name.bvh", 6, "joint without a name; expected a name after ROOT/JOINT, found end of line"},
    {"bad_channels_count.bvh", 9, "bad CHANNELS count of joint 'Leg'; expected a count from 0 to 6, found '7'"},
    {"bad_channels_fewer.bvh", 9,
     "CHANNELS of joint 'Leg' lists fewer names than its count; expected 4 channel names, found 3"},
    {"bad_channels_more.bvh", 9,
     "CHANNELS of joint 'Leg' lists more names than its count; expected 2 channel names, found more"},
    {"bad_channel_name.bvh", 9,
     "bad channel name in joint 'Leg'; expected Xposition, Yposition, Zposition, Xrotation, "
     "Yrotation or Zrotation, found 'Wrotation'"},
    {"bad_channel_repeat.bvh", 9, "channel listed twice in joint 'Leg'; expected each channel once, found 'Zrotation'"},
    {"bad_missing_offset.bvh", 13, "joint 'Leg' has no OFFSET; expected OFFSET before '}'"},
    {"bad_second_offset.bvh", 9, "joint 'Leg' has a second OFFSET; expected one OFFSET"},
    {"bad_offset_short.bvh", 8, "bad OFFSET of joint 'Leg'; expected 3 finite numbers, found 'CHANNELS'"},
    {"bad_offset_nan.bvh", 8, "bad OFFSET of joint 'Leg'; expected 3 finite numbers, found 'nan'"},
    {"bad_end_site_channels.bvh", 13, "End Site with CHANNELS; expected only an OFFSET in an End Site"},
    {"bad_end_not_site.bvh", 10, "'End' not followed by 'Site'; expected End Site, found 'Stie'"},
    {"bad_root_inside.bvh", 6, "ROOT inside joint 'Hips'; expected JOINT, found ROOT"},
    {"bad_unexpected_token.bvh", 9,
     "unexpected token in joint 'Leg'; expected OFFSET, CHANNELS, JOINT, End Site or '}', "
     "found 'ROTATION'"},
    {"bad_two_roots.bvh", 16, "a second ROOT; expected one skeleton per file, then MOTION, found ROOT"},
    {"bad_no_motion.bvh", 16, "file ends after the hierarchy; expected MOTION, found end of file"},
    {"bad_frames_missing.bvh", 18, "bad MOTION header; expected 'Frames: N', found '0 10 0 0 0 0 0 0 0'"},
    {"bad_frames_value.bvh", 17, "bad Frames count; expected a whole number >= 0, found 'two'"},
    {"bad_frames_negative.bvh", 17, "bad Frames count; expected a whole number >= 0, found '-2'"},
    {"bad_frame_time_zero.bvh", 18, "Frame Time is not positive; expected a time > 0 s, found '0'"},
    {"bad_frame_time_negative.bvh", 18, "Frame Time is not positive; expected a time > 0 s, found '-0.0333333'"},
    {"bad_frame_time_nan.bvh", 18, "bad Frame Time; expected a finite number of seconds, found 'nan'"},
    {"bad_no_channels.bvh", 17, "frames but no channels; expected CHANNELS in the hierarchy, found none"},
    {"bad_row_short.bvh", 20, "wrong number of values in frame 1; expected 9, found 8"},
    {"bad_row_long.bvh", 19, "wrong number of values in frame 0; expected 9, found 10"},
    {"bad_truncated.bvh", 21,
     "truncated motion: the file ends after 2 frame rows; expected 3 rows (Frames header), found 2"},
    {"bad_truncated_mid_row.bvh", 20, "wrong number of values in frame 1; expected 9, found 4"},
    {"bad_extra_rows.bvh", 20, "more frame rows than the Frames header declares; expected Frames: 1, found more rows"},
    {"bad_value_nan.bvh", 20, "bad value in frame 1 (not finite); expected a finite number, found 'nan'"},
    {"bad_value_inf.bvh", 19, "bad value in frame 0 (not finite); expected a finite number, found '-inf'"},
    {"bad_value_overflow.bvh", 20, "bad value in frame 1 (not finite); expected a finite number, found '1e400'"},
    {"bad_value_junk.bvh", 20, "bad value in frame 1 (not a number); expected a finite number, found '1.5x'"},
};

std::string fixture(const std::string& name) { return p2m::test::fixture("bvh/" + name); }

// The message must start with "<path>:<line>: " (or "<path>: ") and contain `words`.
void check_failure(const p2m::Result<Clip>& r, const std::string& path, int line, const std::string& words) {
  REQUIRE_FALSE(r);
  const std::string prefix = line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
  CHECK_MESSAGE(r.message().rfind(prefix, 0) == 0, r.message());
  CHECK_MESSAGE(r.message().find(words) != std::string::npos, r.message());
}

}  // namespace

TEST_CASE("every bad BVH fixture fails with its message at its line") {
  for (const BadFixture& b : kBad) {
    INFO(b.file);
    const std::string path = fixture(b.file);
    REQUIRE(std::filesystem::exists(path));
    check_failure(read_bvh_file(path), path, b.line, b.message);
  }
}

TEST_CASE("every bad_*.bvh in the fixture folder has an expectation") {
  std::set<std::string> listed;
  for (const BadFixture& b : kBad) listed.insert(b.file);
  int seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(p2m::test::fixture("bvh"))) {
    const std::string name = e.path().filename().string();
    if (name.rfind("bad_", 0) != 0) continue;
    ++seen;
    CHECK_MESSAGE(listed.count(name) == 1, name);
  }
  CHECK(seen == static_cast<int>(listed.size()));
}

TEST_CASE("the joint cap counts End Sites and names the line of the joint past it") {
  BvhReadOptions o;
  o.max_joints = 2;
  const std::string path = fixture("good_minimal.bvh");
  check_failure(read_bvh_file(path, o), path, 10, "too many joints; expected at most 2, found more");
}

TEST_CASE("the frame cap is checked on the Frames line") {
  BvhReadOptions o;
  o.max_frames = 1;
  const std::string path = fixture("good_minimal.bvh");
  check_failure(read_bvh_file(path, o), path, 17, "too many frames; expected at most 1, found 2");
}

TEST_CASE("the sample cap bounds frames x joints before anything is allocated") {
  BvhReadOptions o;
  o.max_samples = 5;
  const std::string path = fixture("good_minimal.bvh");
  check_failure(read_bvh_file(path, o), path, 17, "motion too large (frames x joints); expected at most 5, found 6");
}

TEST_CASE("the file-size cap applies to text handed to parse_bvh too") {
  BvhReadOptions o;
  o.max_file_bytes = 100;
  const std::string text(101, ' ');
  check_failure(parse_bvh(text, "mem.bvh", o), "mem.bvh", 0,
                "file too large; expected at most 100 bytes, found 101 bytes");
}

TEST_CASE("the minimal fixture reads as its numbers say") {
  auto r = read_bvh_file(fixture("good_minimal.bvh"));
  REQUIRE_MESSAGE(r, r.message());
  CHECK(r->skeleton.names() == std::vector<std::string>{"Hips", "Leg", "Leg_End"});
  CHECK(r->motion.frame_count() == 2);
  CHECK(r->motion.frame_time_s() == 0.0333333);
  CHECK(length(r->motion.root_translation(1) - Vec3{1, 10, 0}) == 0);
  // Frame 1: Hips Zrotation 5 degrees, Leg Zrotation 10 degrees.
  CHECK(angle_between_rad(r->motion.rotation(1, 0), axis_angle({0, 0, 1}, deg_to_rad(5))) < 1e-7);
  CHECK(angle_between_rad(r->motion.rotation(1, 1), axis_angle({0, 0, 1}, deg_to_rad(10))) < 1e-7);
}

TEST_CASE(
    "the variants fixture (BOM, CRLF, lowercase, glued brace, spaced name, exponents) reads like the minimal one") {
  auto a = read_bvh_file(fixture("good_minimal.bvh"));
  auto b = read_bvh_file(fixture("good_variants.bvh"));
  REQUIRE(a);
  REQUIRE_MESSAGE(b, b.message());
  CHECK(b->skeleton.names() == std::vector<std::string>{"Hips", "Left Leg", "Left Leg_End"});
  CHECK(b->skeleton.parents() == a->skeleton.parents());
  CHECK(b->skeleton.desc().channels == a->skeleton.desc().channels);
  REQUIRE(b->motion.frame_count() == 2);
  CHECK(b->motion.frame_time_s() == a->motion.frame_time_s());
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < 3; ++j) {
      CHECK(length(b->motion.translation(f, j) - a->motion.translation(f, j)) == 0);
      CHECK(dot(b->motion.rotation(f, j), a->motion.rotation(f, j)) == doctest::Approx(1.0).epsilon(1e-15));
    }
}

TEST_CASE("the zero-frame fixture gives the rest pose and a warning") {
  auto r = read_bvh_file(fixture("good_zero_frames.bvh"));
  REQUIRE_MESSAGE(r, r.message());
  CHECK(r->motion.frame_count() == 1);
  CHECK(length(r->motion.translation(0, 1) - Vec3{0, -10, 0}) == 0);
  CHECK(r.warnings.size() == 1);
}
