// Status and Result: how every library in the project reports failures from outside input.
// Libraries never print or exit; they return one of these and app/ decides what to show.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/check.h"

namespace p2m {

// One failure, already formatted as `file:line: what; expected X, found Y` (parts optional).
// [[nodiscard]]: a dropped Status is a dropped error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  static Status ok() { return Status(); }
  static Status error(std::string message) {
    Status s;
    s.message_ = std::move(message);
    s.failed_ = true;
    return s;
  }
  bool is_ok() const { return !failed_; }
  explicit operator bool() const { return !failed_; }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
  bool failed_ = false;
};

// Formats the project's one error line. `line` <= 0 omits the line number.
std::string format_error(const std::string& file, int line, const std::string& what,
                         const std::string& expected = {}, const std::string& found = {});

// A value or a failure; warnings never fail a load and travel with the value. Built from a
// Status only when that Status is an error (an ok Status has no value to carry), and its value
// is only taken after testing it: both are checked in every build.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {  // NOLINT
    P2M_CHECK(!status_.is_ok(), "build a Result from an error Status, or from a value");
  }
  bool is_ok() const { return value_.has_value(); }
  explicit operator bool() const { return is_ok(); }
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }
  T& value() { return checked(); }
  const T& value() const { return checked(); }
  T* operator->() { return &checked(); }
  const T* operator->() const { return &checked(); }
  T& operator*() { return checked(); }
  const T& operator*() const { return checked(); }
  std::vector<std::string> warnings;

 private:
  T& checked() const {
    if (!value_) check_failed(__FILE__, __LINE__, "is_ok()", ("test a Result before taking its value; it holds the error: " + status_.message()).c_str());
    return const_cast<T&>(*value_);
  }
  std::optional<T> value_;
  Status status_;
};

}  // namespace p2m
