// A minimal streaming JSON writer for the CLI's --json outputs (no DOM, no dependencies).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace p2m::app {

class JsonOut {
 public:
  std::string str() const { return out_; }
  JsonOut& begin_object() { sep(); out_ += '{'; first_ = true; return *this; }
  JsonOut& end_object() { out_ += '}'; first_ = false; return *this; }
  JsonOut& begin_array() { sep(); out_ += '['; first_ = true; return *this; }
  JsonOut& end_array() { out_ += ']'; first_ = false; return *this; }
  JsonOut& key(const std::string& k) {
    sep();
    string_literal(k);
    out_ += ':';
    first_ = true;  // the value that follows needs no comma
    return *this;
  }
  JsonOut& value(const std::string& s) { sep(); string_literal(s); return *this; }
  JsonOut& value(const char* s) { return value(std::string(s)); }
  JsonOut& value(bool b) { sep(); out_ += b ? "true" : "false"; return *this; }
  JsonOut& value(int v) { sep(); out_ += std::to_string(v); return *this; }
  JsonOut& value(size_t v) { sep(); out_ += std::to_string(v); return *this; }
  JsonOut& value(double v) {
    sep();
    if (!std::isfinite(v)) {
      out_ += "null";  // JSON has no NaN; callers validate before they get here
      return *this;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    out_ += buf;
    return *this;
  }
  template <class T>
  JsonOut& field(const std::string& k, const T& v) { key(k); return value(v); }
  JsonOut& field_strings(const std::string& k, const std::vector<std::string>& v) {
    key(k).begin_array();
    for (const auto& s : v) value(s);
    return end_array();
  }
  JsonOut& field_ints(const std::string& k, const std::vector<int>& v) {
    key(k).begin_array();
    for (int x : v) value(x);
    return end_array();
  }

 private:
  void sep() {
    if (!first_) out_ += ',';
    first_ = false;
  }
  void string_literal(const std::string& s) {
    out_ += '"';
    for (unsigned char c : s) {
      if (c == '"' || c == '\\') { out_ += '\\'; out_ += static_cast<char>(c); }
      else if (c < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out_ += b; }
      else out_ += static_cast<char>(c);
    }
    out_ += '"';
  }
  std::string out_;
  bool first_ = true;
};

}  // namespace p2m::app
