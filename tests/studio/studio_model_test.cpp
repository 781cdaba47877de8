// The studio model on real files: loading, errors into the log, pairing and its edits, drops,
// contact strips against the engine's contact labels.
#include <doctest/doctest.h>

#include <algorithm>
#include <thread>

#include "app/studio/studio.h"
#include "engine/analysis.h"
#include "tests/test_paths.h"

using namespace p2m::studio;
using p2m::test::shared_data;

namespace {
const std::string kDog = shared_data("dog/D1_010_KAN01_002.bvh");
const std::string kTrex = p2m::test::source_path("samples/trex_poses.bvh");
}  // namespace

TEST_CASE("a file that fails to load is a log error and leaves the studio as it was") {
  Studio s{Settings{}};
  REQUIRE(s.open_source(kDog));
  CHECK_FALSE(s.open_source(p2m::test::fixture("bvh/bad_truncated.bvh")));
  CHECK_FALSE(s.open_target("/no/such/file.glb"));
  REQUIRE(s.source);
  CHECK(s.source->path == kDog);
  CHECK_FALSE(s.target);
  CHECK(s.log.error_count() == 2);
  CHECK(s.log.entries().back().level == LogLevel::kError);
  CHECK(s.log.entries().back().text.find("file.glb") != std::string::npos);
}

TEST_CASE("opening a source sets the clock to the clip and remembers the file") {
  Studio s{Settings{}};
  REQUIRE(s.open_source(kDog));
  CHECK(s.playback.frame_count() == 155);
  CHECK(s.playback.fps() == doctest::Approx(60.0));
  CHECK(s.settings.source_path == kDog);
  CHECK(s.settings.recent.front() == kDog);
}

TEST_CASE("a file dropped on the left half opens a source, on the right half a target") {
  Studio s{Settings{}};
  s.open_dropped(kDog, 0.2f);
  s.open_dropped(kTrex, 0.8f);
  CHECK(s.loading());
  s.finish_loads();
  CHECK_FALSE(s.loading());
  CHECK(s.failed_loads() == 0);
  REQUIRE(s.source);
  REQUIRE(s.target);
  CHECK(s.source->path == kDog);
  CHECK(s.target->path == kTrex);
}

TEST_CASE("a glTF target opens as a pose set") {
  Studio s{Settings{}};
  REQUIRE(s.open_target(shared_data("gltf/Fox.glb")));
  CHECK(s.target->poses.size() >= 3);  // Survey, Walk, Run (+ rest)
  CHECK(s.view(Side::kTarget) == &s.target->view);
}

TEST_CASE("source and target are paired; a dropped joint disappears from the pairing") {
  Studio s{Settings{}};
  REQUIRE(s.open_source(kDog));
  REQUIRE(s.open_target(shared_data("gltf/Fox.glb")));
  REQUIRE(s.pairing);
  auto has_tail = [](const PairingSide& side) {
    for (const PairedChain& c : side.chains)
      if (c.role == "tail") return true;
    return false;
  };
  REQUIRE(has_tail(s.pairing->source));
  // Drop the dog's tail at its first joint: the tail chain goes and its joints are listed as dropped.
  std::string tail_top;
  for (const PairedChain& c : s.pairing->source.chains)
    if (c.role == "tail") tail_top = c.joints.front();
  PairingEdits e;
  e.source_drop = {tail_top};
  s.set_pairing_edits(e);
  if (s.pairing) {
    CHECK_FALSE(has_tail(s.pairing->source));
    CHECK(std::find(s.pairing->source.dropped.begin(), s.pairing->source.dropped.end(), tail_top) != s.pairing->source.dropped.end());
  } else {
    CHECK(s.pairing_error.find("tail") != std::string::npos);  // or the pairing says why it cannot do without
  }
}

TEST_CASE("contact strips of the source equal the engine's labels of each foot") {
  Studio s{Settings{}};
  REQUIRE(s.open_source(kDog));
  const ClipView& v = s.source->view;
  REQUIRE(s.strips.frames == 155);
  REQUIRE(s.strips.labels.size() == v.analysis.feet.size());  // no target: the source's own feet
  for (size_t r = 0; r < v.analysis.feet.size(); ++r) {
    const auto expected = p2m::engine::foot_contacts(v.clip->skeleton, v.clip->motion, {v.analysis.feet[r]}, v.analysis.height);
    CHECK(s.strips.source[r] == expected);
    CHECK(s.strips.target[r].empty());
  }
  int in_contact = 0;
  for (const auto& row : s.strips.source)
    for (unsigned char c : row) in_contact += c;
  CHECK(in_contact > 0);  // a gallop still plants its feet
}

TEST_CASE("contact strip disagreements count frames where source and target differ") {
  ContactStrips c;
  c.frames = 5;
  c.labels = {"hind-left"};
  c.source = {{1, 1, 0, 0, 1}};
  c.target = {{1, 0, 0, 1, 1}};
  CHECK(c.disagreements(0) == 2);
  CHECK(c.disagreements(1) == 0);
}

TEST_CASE("training threads default to every core, at least one; the setting wins") {
  Studio s{Settings{}};
  CHECK(s.threads_for_training() == static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  s.settings.compute_threads = 3;
  CHECK(s.threads_for_training() == 3);
}

TEST_CASE("exporting without a retargeted preview is a log error") {
  Studio s{Settings{}};
  REQUIRE(s.open_source(kDog));
  CHECK_FALSE(s.export_retargeted("/tmp/never.bvh"));
  CHECK(s.log.entries().back().text.find("nothing to export") != std::string::npos);
}

TEST_CASE("a load on a worker thread reports its progress and the newest request for a side wins") {
  LoadProgress progress;
  auto doc = load_source_document(kDog, &progress);
  REQUIRE(doc);
  CHECK(progress.read.load() == 1.0f);  // every row read
  CHECK(progress.analyzing.load());
  CHECK(progress.fraction() == doctest::Approx(0.85f));

  Studio s{Settings{}};
  s.request_open(Side::kSource, kDog);
  s.request_open(Side::kSource, kTrex);  // replaces the first before it is applied
  s.request_open(Side::kTarget, "/no/such/file.bvh");
  s.finish_loads();
  REQUIRE(s.source);
  CHECK(s.source->path == kTrex);
  CHECK_FALSE(s.target);
  CHECK(s.failed_loads() == 1);
  CHECK(s.log.error_count() == 1);
}

TEST_CASE("an end-effector edit re-pairs with the chosen joint and is kept in the settings") {
  Studio s{Settings{}};
  REQUIRE(s.open_source(kDog));
  REQUIRE(s.open_target(shared_data("zoo/truebones_Chicken_Walk.bvh")));
  REQUIRE(s.pairing);
  const auto head_of = [&](const PairingInfo& p) {
    for (const Correspondence& c : p.end_effectors)
      if (c.role == "head") return c.target_joint;
    return std::string();
  };
  CHECK(head_of(*s.pairing) == "Bip01_Head");
  PairingEdits e;
  e.target_ee = {{"head", "Bip01_Neck2"}};
  s.set_pairing_edits(e);
  REQUIRE_MESSAGE(s.pairing, s.pairing_error);
  CHECK(head_of(*s.pairing) == "Bip01_Neck2");
  CHECK(std::find(s.pairing->target.joints.begin(), s.pairing->target.joints.end(), "Bip01_Head") !=
        s.pairing->target.joints.end());  // every joint of the file stays choosable
  CHECK(s.settings.target_ee == std::vector<std::string>{"head=Bip01_Neck2"});
  // A studio started from these settings has the same edits.
  Studio again{s.settings};
  CHECK(again.pairing_edits == e);
  // An override naming no joint is refused with the file named; the edits can be undone.
  e.target_ee = {{"head", "NoSuchJoint"}};
  s.set_pairing_edits(e);
  CHECK_FALSE(s.pairing);
  CHECK(s.pairing_error.find("truebones_Chicken_Walk.bvh") != std::string::npos);
  CHECK(s.pairing_error.find("NoSuchJoint") != std::string::npos);
}
