// BVH reader: a hand-computed tiny file, every real file in shared/data checked against counts
// taken from its text independently, and the tolerated variants of the format.
#include "engine/bvh_reader.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/kinematics.h"
#include "tests/test_paths.h"

using namespace p2m::engine;

namespace {

// Three joints with hand-picked numbers: 6 channels on the root, two rotation channels on Arm
// (X then Z), a lone Yposition on Tail, and two End Sites.
const char* kTiny =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Arm\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 2 Xrotation Zrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 0 5\n"
    "    }\n"
    "  }\n"
    "  JOINT Tail\n"
    "  {\n"
    "    OFFSET 1 2 3\n"
    "    CHANNELS 1 Yposition\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -1 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.04\n"
    "1 2 3 90 0 0 90 90 7\n"
    "0 0 0 0 0 0 0 0 2\n";

double quat_gap(Quat a, Quat b) {  // q and -q are the same rotation
  const double d = std::fabs(dot(normalize(a), normalize(b)));
  return 1 - std::min(1.0, d);
}

double gap(Vec3 a, Vec3 b) { return length(a - b); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> shared_bvh_files() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(p2m::test::shared_data("")))
    if (e.path().extension() == ".bvh") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Hand-built elementary rotation matrix (independent of math.cpp's Euler code).
Mat3 axis_matrix(const std::string& channel, double deg) {
  const double c = std::cos(deg * kPi / 180), s = std::sin(deg * kPi / 180);
  Mat3 m;
  if (channel[0] == 'X' || channel[0] == 'x') m.m = {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
  if (channel[0] == 'Y' || channel[0] == 'y') m.m = {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
  if (channel[0] == 'Z' || channel[0] == 'z') m.m = {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
  return m;
}

}  // namespace

TEST_CASE("a tiny hand-written BVH gives the expected skeleton") {
  auto clip = parse_bvh(kTiny, "tiny.bvh");
  REQUIRE_MESSAGE(clip, clip.message());
  const Skeleton& sk = clip->skeleton;
  REQUIRE(sk.joint_count() == 5);
  CHECK(sk.names() == std::vector<std::string>{"Hips", "Arm", "Arm_End", "Tail", "Tail_End"});
  CHECK(sk.parents() == std::vector<int>{-1, 0, 1, 0, 3});
  CHECK(sk.desc().end_site == std::vector<bool>{false, false, true, false, true});
  CHECK(gap(sk.rest_offset(1), {0, 10, 0}) == 0);
  CHECK(gap(sk.rest_offset(2), {0, 0, 5}) == 0);
  CHECK(gap(sk.rest_offset(4), {0, -1, 0}) == 0);
  CHECK(sk.channels(0).size() == 6);
  CHECK(sk.rotation_order(0) == EulerOrder::ZXY);
  CHECK(sk.channels(1) == std::vector<Channel>{Channel::Xrotation, Channel::Zrotation});
  CHECK(sk.channels(3) == std::vector<Channel>{Channel::Yposition});
  CHECK(sk.channels(2).empty());
  CHECK(clip->name == "tiny");
  CHECK(clip->motion.frame_count() == 2);
  CHECK(clip->motion.frame_time_s() == doctest::Approx(0.04));
}

TEST_CASE("a tiny hand-written BVH gives the expected local transforms") {
  auto clip = parse_bvh(kTiny, "tiny.bvh");
  REQUIRE(clip);
  const Motion& m = clip->motion;
  const double h = std::sqrt(0.5);
  // Position channels replace the offset: the root's (0,0,0) becomes (1,2,3); Tail keeps x and z.
  CHECK(gap(m.translation(0, 0), {1, 2, 3}) == 0);
  CHECK(gap(m.translation(0, 3), {1, 7, 3}) == 0);
  CHECK(gap(m.translation(1, 3), {1, 2, 3}) == 0);
  CHECK(gap(m.translation(0, 1), {0, 10, 0}) == 0);
  // Root Zrotation 90: (cos 45, 0, 0, sin 45). Arm Rx(90) * Rz(90), multiplied out by hand.
  CHECK(quat_gap(m.rotation(0, 0), {h, 0, 0, h}) < 1e-12);
  CHECK(quat_gap(m.rotation(0, 1), {0.5, 0.5, -0.5, 0.5}) < 1e-12);
  CHECK(quat_gap(m.rotation(0, 3), {1, 0, 0, 0}) < 1e-12);
  CHECK(quat_gap(m.rotation(1, 1), {1, 0, 0, 0}) < 1e-12);
}

TEST_CASE("a tiny hand-written BVH gives the hand-computed world positions") {
  auto clip = parse_bvh(kTiny, "tiny.bvh");
  REQUIRE(clip);
  const WorldPose p = world_pose(clip->skeleton, clip->motion, 0);
  // Arm = (1,2,3) + Rz90 (0,10,0); its End = Arm + Rz90 Rx90 Rz90 (0,0,5) = Arm + (5,0,0);
  // Tail = (1,2,3) + Rz90 (1,7,3); its End = Tail + Rz90 (0,-1,0).
  CHECK(gap(p.positions[0], {1, 2, 3}) < 1e-12);
  CHECK(gap(p.positions[1], {-9, 2, 3}) < 1e-12);
  CHECK(gap(p.positions[2], {-4, 2, 3}) < 1e-12);
  CHECK(gap(p.positions[3], {-6, 3, 6}) < 1e-12);
  CHECK(gap(p.positions[4], {-5, 3, 6}) < 1e-12);
}

TEST_CASE("every BVH in shared/data parses with the counts its own text declares") {
  const auto files = shared_bvh_files();
  REQUIRE(files.size() >= 20);
  for (const auto& path : files) {
    INFO(path);
    // Counted from the text alone: ROOT/JOINT lines, End lines, channels, Frames, Frame Time.
    std::istringstream in(slurp(path));
    std::string line, last_row;
    int joints = 0, end_sites = 0, channels = 0;
    long frames = -1;
    double frame_time = 0;
    std::vector<std::string> root_channels;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string w;
      ls >> w;
      if (w == "ROOT" || w == "JOINT") ++joints;
      if (w == "End") ++end_sites;
      if (w == "CHANNELS") {
        int n = 0;
        ls >> n;
        channels += n;
        if (root_channels.empty())
          for (std::string c; ls >> c;) root_channels.push_back(c);
      }
      if (w == "Frames:") ls >> frames;
      if (w == "Frame") {
        ls >> w >> frame_time;
      }
      if (!w.empty() && (std::isdigit(static_cast<unsigned char>(w[0])) || w[0] == '-')) last_row = line;
    }
    auto clip = read_bvh_file(path);
    REQUIRE_MESSAGE(clip, clip.message());
    const Skeleton& sk = clip->skeleton;
    CHECK(sk.joint_count() == joints + end_sites);
    int non_end = 0;
    for (int j = 0; j < sk.joint_count(); ++j) non_end += !sk.is_end_site(j);
    CHECK(non_end == joints);
    CHECK(clip->motion.frame_count() == frames);
    CHECK(clip->motion.frame_time_s() == doctest::Approx(frame_time).epsilon(1e-12));
    // The last row, parsed independently: its length and the root's transform.
    std::istringstream rs(last_row);
    std::vector<double> v;
    for (double x; rs >> x;) v.push_back(x);
    REQUIRE(static_cast<int>(v.size()) == channels);
    REQUIRE(root_channels.size() == 6);
    const int last = clip->motion.frame_count() - 1;
    CHECK(gap(clip->motion.root_translation(last), {v[0], v[1], v[2]}) < 1e-12 * (1 + length({v[0], v[1], v[2]})));
    const Mat3 expected =
        axis_matrix(root_channels[3], v[3]) * axis_matrix(root_channels[4], v[4]) * axis_matrix(root_channels[5], v[5]);
    const Mat3 got = to_matrix(clip->motion.rotation(last, 0));
    double worst = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(expected[r][c] - got[r][c]));
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("namespaced names and End Site names come out of the Mixamo file") {
  auto clip = read_bvh_file(p2m::test::shared_data("human/mixamo_Joe_Walk-In-Circle.bvh"));
  REQUIRE(clip);
  CHECK(clip->skeleton.name(0) == "mixamorig7:Hips");
  CHECK(clip->skeleton.find("mixamorig7:Spine") == 1);
  CHECK(clip->skeleton.rotation_order(0) == EulerOrder::XYZ);
  // The End Site under the joint "mixamorig7:HeadTop_End" (line 26 of the file).
  const int top = clip->skeleton.find("mixamorig7:HeadTop_End");
  const int end = clip->skeleton.find("mixamorig7:HeadTop_End_End");
  REQUIRE(top >= 0);
  REQUIRE(end >= 0);
  CHECK(clip->skeleton.parent(end) == top);
  CHECK(clip->skeleton.is_end_site(end));
  CHECK_FALSE(clip->skeleton.is_end_site(top));
}

TEST_CASE("CRLF, tabs, lowercase keywords, header spacing and a missing final newline read the same") {
  std::string v = kTiny;
  auto replace_all = [&](const std::string& a, const std::string& b) {
    for (size_t p = 0; (p = v.find(a, p)) != std::string::npos; p += b.size()) v.replace(p, a.size(), b);
  };
  replace_all("\n", "\r\n");
  replace_all("  ", "\t");
  replace_all("OFFSET", "offset");
  replace_all("JOINT", "Joint");
  replace_all("End Site", "end site");
  replace_all("Frame Time: ", "FRAME TIME :\t");
  replace_all("Frames: ", "Frames:\t");
  v.resize(v.size() - 2);  // drop the last "\r\n"
  auto a = parse_bvh(kTiny, "a.bvh");
  auto b = parse_bvh(v, "b.bvh");
  REQUIRE(a);
  REQUIRE_MESSAGE(b, b.message());
  CHECK(b->skeleton.names() == a->skeleton.names());
  CHECK(b->motion.frame_count() == 2);
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < 5; ++j) {
      CHECK(gap(a->motion.translation(f, j), b->motion.translation(f, j)) == 0);
      CHECK(quat_gap(a->motion.rotation(f, j), b->motion.rotation(f, j)) == 0);
    }
}

TEST_CASE("scientific notation, a plus sign and a UTF-8 BOM are accepted") {
  std::string v = std::string("\xEF\xBB\xBF") + kTiny;
  v.replace(v.find("1 2 3 90"), 8, "1e0 +2 0.3E+1 9.0e1");
  auto b = parse_bvh(v, "b.bvh");
  REQUIRE_MESSAGE(b, b.message());
  CHECK(gap(b->motion.translation(0, 0), {1, 2, 3}) < 1e-15);
  CHECK(quat_gap(b->motion.rotation(0, 0), {std::sqrt(0.5), 0, 0, std::sqrt(0.5)}) < 1e-12);
}

TEST_CASE("a joint name is the rest of its line, and a brace may share the line") {
  std::string v = kTiny;
  v.replace(v.find("JOINT Arm\n  {"), 13, "JOINT Left Arm {");
  auto b = parse_bvh(v, "b.bvh");
  REQUIRE_MESSAGE(b, b.message());
  CHECK(b->skeleton.name(1) == "Left Arm");
  CHECK(b->skeleton.name(2) == "Left Arm_End");
}

TEST_CASE("End Site names avoid a joint already called <parent>_End") {
  std::string v = kTiny;
  v.replace(v.find("JOINT Tail"), 10, "JOINT Arm_End");
  auto b = parse_bvh(v, "b.bvh");
  REQUIRE_MESSAGE(b, b.message());
  CHECK(b->skeleton.names() == std::vector<std::string>{"Hips", "Arm", "Arm_End2", "Arm_End", "Arm_End_End"});
}

TEST_CASE("Frames: 0 gives the rest pose as one frame with a warning") {
  std::string v = kTiny;
  v = v.substr(0, v.find("Frames:")) + "Frames: 0\nFrame Time: 0.04\n";
  auto b = parse_bvh(v, "b.bvh");
  REQUIRE_MESSAGE(b, b.message());
  CHECK(b->motion.frame_count() == 1);
  CHECK(gap(b->motion.translation(0, 3), {1, 2, 3}) == 0);
  REQUIRE(b.warnings.size() == 1);
  CHECK(b.warnings[0].find("rest pose") != std::string::npos);
}

TEST_CASE("read_bvh_file checks the size cap before reading") {
  BvhReadOptions o;
  o.max_file_bytes = 1000;
  const std::string path = p2m::test::shared_data("dog/D1_010_KAN01_002.bvh");
  auto r = read_bvh_file(path, o);
  REQUIRE_FALSE(r);
  CHECK(r.message().find("file too large; expected at most 1000 bytes, found 90422 bytes") != std::string::npos);
  CHECK(r.message().rfind(path + ": ", 0) == 0);
}

TEST_CASE("read_bvh_file names a missing file") {
  auto r = read_bvh_file("/nonexistent/dir/x.bvh");
  REQUIRE_FALSE(r);
  CHECK(r.message().find("/nonexistent/dir/x.bvh: cannot read file") == 0);
}

TEST_CASE("the default joint cap rejects joint 1025 at its line") {
  std::string v = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  for (int j = 1; j <= 1024; ++j) v += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n}\n";
  v += "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
  auto r = parse_bvh(v, "big.bvh");
  REQUIRE_FALSE(r);
  // Joint j1024 is the 1025th joint; its JOINT line is 5 + 4 * 1023 + 1.
  CHECK(r.message().find("big.bvh:" + std::to_string(5 + 4 * 1023 + 1) + ": too many joints; expected at most 1024") ==
        0);
}

TEST_CASE("CR-only line ends and a name after End Site are tolerated") {
  std::string v = kTiny;
  v.replace(v.find("End Site\n"), 9, "End Site ArmTip\n");
  for (char& c : v)
    if (c == '\n') c = '\r';
  auto b = parse_bvh(v, "b.bvh");
  REQUIRE_MESSAGE(b, b.message());
  CHECK(b->skeleton.names() == std::vector<std::string>{"Hips", "Arm", "Arm_End", "Tail", "Tail_End"});
  CHECK(b->motion.frame_count() == 2);
  CHECK(length(b->motion.translation(0, 3) - Vec3{1, 7, 3}) == 0);
}

TEST_CASE("rotation channels compose like from_euler_deg in each of the six orders") {
  const char* orders[6] = {"Xrotation Yrotation Zrotation", "Xrotation Zrotation Yrotation",
                           "Yrotation Xrotation Zrotation", "Yrotation Zrotation Xrotation",
                           "Zrotation Xrotation Yrotation", "Zrotation Yrotation Xrotation"};
  const EulerOrder expected[6] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                                  EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};
  std::string v = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 " + std::string(orders[0]) + "\n";
  for (int j = 1; j < 6; ++j) v += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 " + orders[j] + "\n";
  v += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int j = 0; j < 6; ++j) v += "}\n";
  v += "MOTION\nFrames: 1\nFrame Time: 0.1\n";
  for (int j = 0; j < 6; ++j) v += "30 -45.5 170 ";
  auto r = parse_bvh(v, "orders.bvh");
  REQUIRE_MESSAGE(r, r.message());
  for (int j = 0; j < 6; ++j) {
    CHECK(r->skeleton.rotation_order(j) == expected[j]);
    const Quat want = from_euler_deg(expected[j], {30, -45.5, 170});
    CHECK(quat_gap(r->motion.rotation(0, j), want) < 1e-15);
  }
}
