// The atomic write helper: a whole new file or the old one, never a temporary left behind.
#include <unistd.h>

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/atomic_file.h"

namespace fs = std::filesystem;
using p2m::Status;
using p2m::engine::write_file_atomically;

namespace {

struct TempDir {
  fs::path dir;
  explicit TempDir(const std::string& tag) : dir(fs::temp_directory_path() / ("p2m_atomic_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

}  // namespace

TEST_CASE("write_file_atomically replaces an existing file whole and leaves nothing else") {
  TempDir t("replace");
  const std::string path = t.path("out.txt");
  put(path, "an older, longer file that must not survive in part");
  const std::string text("new\0bytes", 9);
  REQUIRE(write_file_atomically(path, text));
  CHECK(slurp(path) == text);
  CHECK(t.entries() == std::vector<std::string>{"out.txt"});
}

TEST_CASE("write_file_atomically gives the file the permissions a plain open would") {
  TempDir t("mode");
  put(t.path("plain.txt"), "x");
  REQUIRE(write_file_atomically(t.path("atomic.txt"), "x"));
  CHECK(fs::status(t.path("atomic.txt")).permissions() == fs::status(t.path("plain.txt")).permissions());
}

TEST_CASE("write_file_atomically into a missing folder fails with one line and creates nothing") {
  const Status s = write_file_atomically("/nonexistent_p2m_atomic_dir/out.bin", "bytes");
  REQUIRE_FALSE(s);
  CHECK(s.message() ==
        "/nonexistent_p2m_atomic_dir/out.bin: cannot create a temporary file; expected a writable folder, found No such "
        "file or directory");
  CHECK_FALSE(fs::exists("/nonexistent_p2m_atomic_dir"));
}

TEST_CASE("a failing rename removes the temporary file and keeps what was at the path") {
  TempDir t("rename");
  // A non-empty folder where the file should go: rename(2) cannot replace it.
  fs::create_directories(t.dir / "taken" / "inside");
  const Status s = write_file_atomically(t.path("taken"), "bytes");
  REQUIRE_FALSE(s);
  CHECK(s.message().find(t.path("taken") + ": cannot rename the temporary file into place") == 0);
  CHECK(t.entries() == std::vector<std::string>{"taken"});
  CHECK(fs::is_directory(t.dir / "taken" / "inside"));
}

TEST_CASE("a writer callback's error is returned and its partial temporary file removed") {
  TempDir t("callback_error");
  const std::string path = t.path("out.png");
  put(path, "old");
  std::string seen_tmp;
  const Status s = write_file_atomically(path, [&](const std::string& tmp) {
    seen_tmp = tmp;
    put(tmp, "half a fil");
    return Status::error("encoder: out of memory");
  });
  REQUIRE_FALSE(s);
  CHECK(s.message() == "encoder: out of memory");
  CHECK(fs::path(seen_tmp).parent_path() == t.dir);  // beside the target: rename stays atomic
  CHECK(t.entries() == std::vector<std::string>{"out.png"});
  CHECK(slurp(path) == "old");
}

TEST_CASE("a writer callback that succeeds without creating the file is an error") {
  TempDir t("callback_nothing");
  const Status s = write_file_atomically(t.path("out.mp4"), [](const std::string&) { return Status::ok(); });
  REQUIRE_FALSE(s);
  CHECK(s.message().find(t.path("out.mp4") + ": cannot reopen the temporary file to flush it") == 0);
  CHECK(t.entries().empty());
}

TEST_CASE("a writer callback's file is renamed into place") {
  TempDir t("callback_ok");
  const std::string path = t.path("out.bin");
  REQUIRE(write_file_atomically(path, [](const std::string& tmp) {
    put(tmp, "encoded");
    return Status::ok();
  }));
  CHECK(slurp(path) == "encoded");
  CHECK(t.entries() == std::vector<std::string>{"out.bin"});
}

TEST_CASE("temporary names differ between calls in one process") {
  CHECK(p2m::engine::atomic_temp_path("a") != p2m::engine::atomic_temp_path("a"));
  CHECK(p2m::engine::atomic_temp_path("dir/a").rfind("dir/a.tmp-" + std::to_string(::getpid()) + "-", 0) == 0);
}
