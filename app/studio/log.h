// The studio's log panel model: every error, warning and note the user should see, in order.
#pragma once

#include <string>
#include <vector>

namespace p2m::studio {

enum class LogLevel { kInfo, kWarning, kError };

struct LogEntry {
  LogLevel level = LogLevel::kInfo;
  std::string text;
};

class Log {
 public:
  void info(std::string text) { add(LogLevel::kInfo, std::move(text)); }
  void warning(std::string text) { add(LogLevel::kWarning, std::move(text)); }
  void error(std::string text) { add(LogLevel::kError, std::move(text)); }
  const std::vector<LogEntry>& entries() const { return entries_; }
  int error_count() const { return errors_; }
  std::size_t added() const { return added_; }  // every entry ever added (the kept ones are capped)
  void clear() { entries_.clear(), errors_ = 0; }
  // The log keeps the newest kMaxEntries so a flood of warnings cannot grow without bound.
  static constexpr size_t kMaxEntries = 2000;

 private:
  void add(LogLevel level, std::string text) {
    if (level == LogLevel::kError) ++errors_;
    ++added_;
    if (entries_.size() >= kMaxEntries) entries_.erase(entries_.begin());
    entries_.push_back({level, std::move(text)});
  }
  std::vector<LogEntry> entries_;
  std::size_t added_ = 0;
  int errors_ = 0;
};

}  // namespace p2m::studio
