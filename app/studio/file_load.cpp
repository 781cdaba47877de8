// FileLoad: one std::async task per file; the futures carry the documents (or their errors).
#include "app/studio/file_load.h"

namespace p2m::studio {

FileLoad::FileLoad(Kind kind, std::string path)
    : kind_(kind), path_(std::move(path)), started_(std::chrono::steady_clock::now()),
      progress_(std::make_shared<LoadProgress>()) {
  if (kind_ == Kind::kSource)
    source_ = std::async(std::launch::async, [p = path_, pr = progress_] { return load_source_document(p, pr.get()); });
  else
    target_ = std::async(std::launch::async, [p = path_, pr = progress_] { return load_target_document(p, pr.get()); });
}

FileLoad::~FileLoad() { wait(); }

void FileLoad::wait() const {
  if (source_.valid()) source_.wait();
  if (target_.valid()) target_.wait();
}

double FileLoad::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

bool FileLoad::ready() const {
  const auto& valid_ready = [](const auto& f) { return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; };
  return kind_ == Kind::kSource ? valid_ready(source_) : valid_ready(target_);
}

Result<SourceDocument> FileLoad::take_source() {
  if (!source_.valid()) return Status::error(format_error(path_, 0, "no source load", "a load started as a source", "taken or a target"));
  return source_.get();
}

Result<TargetDocument> FileLoad::take_target() {
  if (!target_.valid()) return Status::error(format_error(path_, 0, "no target load", "a load started as a target", "taken or a source"));
  return target_.get();
}

}  // namespace p2m::studio
