// A file opened from the UI loads on a worker thread, so a big file never freezes a frame: the
// studio starts it, draws its progress, and applies the document once it is ready.
#pragma once

#include <chrono>
#include <future>
#include <memory>
#include <string>

#include "app/studio/document.h"

namespace p2m::studio {

class FileLoad {
 public:
  enum class Kind { kSource, kTarget };
  // Starts reading at once on its own thread.
  FileLoad(Kind kind, std::string path);
  ~FileLoad();  // waits for the thread: the document is dropped, never half-used
  FileLoad(const FileLoad&) = delete;
  FileLoad& operator=(const FileLoad&) = delete;

  Kind kind() const { return kind_; }
  const std::string& path() const { return path_; }
  float fraction() const { return progress_->fraction(); }
  double elapsed_s() const;
  bool ready() const;
  void wait() const;
  // Once ready(): the result, exactly once (for the kind that was started).
  Result<SourceDocument> take_source();
  Result<TargetDocument> take_target();

 private:
  Kind kind_;
  std::string path_;
  std::chrono::steady_clock::time_point started_;
  // Shared with the thread, which may still write it while the studio reads it.
  std::shared_ptr<LoadProgress> progress_;
  std::future<Result<SourceDocument>> source_;
  std::future<Result<TargetDocument>> target_;
};

}  // namespace p2m::studio
