// BVH reader: a token lexer for the HIERARCHY section (braces may share lines, keywords in any
// case) and a line-oriented, allocation-free number scanner for the MOTION rows.
#include "engine/bvh_reader.h"
#include "engine/check.h"

#include <sys/mman.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "engine/text_escape.h"

namespace p2m::engine {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_control(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') || c == 0x7f;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto ca = static_cast<unsigned char>(a[i]), cb = static_cast<unsigned char>(b[i]);
    if (std::tolower(ca) != std::tolower(cb)) return false;
  }
  return true;
}

// A token as it appears in a message: quoted, printable, short.
std::string quote(std::string_view s) { return "'" + escape_for_message(s, 40) + "'"; }

// Parses a whole token as a double. Returns false with `why` set when it is not a finite number.
bool parse_double(std::string_view tok, double* out, std::string* why) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  // from_chars rejects a leading '+', which some exporters write; "+-1" stays an error.
  if (b != e && *b == '+' && (b + 1 == e || b[1] != '-')) ++b;
  const auto r = std::from_chars(b, e, *out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    // Overflow is an error; underflow is a tiny number. strtod tells them apart.
    const std::string copy(b, e);
    *out = std::strtod(copy.c_str(), nullptr);
  } else if (r.ec != std::errc() || r.ptr != e) {
    *why = "not a number";
    return false;
  }
  if (!std::isfinite(*out)) {
    *why = "not finite";
    return false;
  }
  return true;
}

struct Token {
  std::string_view text;  // empty at end of input
  int line = 0;
  bool eof() const { return text.empty(); }
};

struct ParseError {
  int line = 0;
  std::string what, expected, found;
};

// The HIERARCHY lexer. Braces are tokens of their own even when glued to a word.
class Lexer {
 public:
  Lexer(const char* begin, const char* end) : p_(begin), end_(end) {}

  // Returns false on a control byte (binary data), leaving `bad_line` and `bad_byte` set.
  bool next(Token* t) {
    while (p_ < end_ && (is_space(*p_) || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    t->line = line_;
    if (p_ == end_) {
      t->text = {};
      return true;
    }
    const char* start = p_;
    if (*p_ == '{' || *p_ == '}') {
      ++p_;
    } else {
      while (p_ < end_ && !is_space(*p_) && *p_ != '\n' && *p_ != '{' && *p_ != '}') {
        if (is_control(static_cast<unsigned char>(*p_))) return binary(*p_);
        ++p_;
      }
    }
    t->text = std::string_view(start, static_cast<size_t>(p_ - start));
    return true;
  }

  // The rest of the current line, trimmed; a trailing '{' is split off into `brace`.
  bool rest_of_line(std::string_view* out, bool* brace) {
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n') {
      if (is_control(static_cast<unsigned char>(*p_))) return binary(*p_);
      ++p_;
    }
    const char* e = p_;
    while (start < e && is_space(*start)) ++start;
    while (e > start && is_space(e[-1])) --e;
    *brace = e > start && e[-1] == '{';
    if (*brace) {
      --e;
      while (e > start && is_space(e[-1])) --e;
    }
    *out = std::string_view(start, static_cast<size_t>(e - start));
    return true;
  }

  // Whether the rest of the current line, past blanks, starts with `c`.
  bool line_rest_starts_with(char c) const {
    const char* q = p_;
    while (q < end_ && is_space(*q)) ++q;
    return q < end_ && *q == c;
  }

  // Moves to the start of the next line; returns false when the current line holds more.
  bool finish_line() {
    while (p_ < end_ && *p_ != '\n') {
      if (!is_space(*p_)) return false;
      ++p_;
    }
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
    return true;
  }

  const char* pos() const { return p_; }
  int line() const { return line_; }
  int bad_line = 0;
  unsigned char bad_byte = 0;

 private:
  bool binary(char c) {
    bad_line = line_;
    bad_byte = static_cast<unsigned char>(c);
    return false;
  }
  const char* p_;
  const char* end_;
  int line_ = 1;
};

// Everything the hierarchy tells about one joint beyond the SkeletonDesc.
struct JointInfo {
  int line = 0;
  int first_value = 0;  // index of its first channel in a frame row
};

class BvhParser {
 public:
  BvhParser(std::string_view text, const BvhReadOptions& o)
      : text_(text), opt_(o), lex_(text.data(), text.data() + text.size()) {}

  bool parse_hierarchy();
  bool parse_motion();
  ParseError err;
  SkeletonDesc sk;
  std::vector<JointInfo> info;
  MotionDesc motion;
  std::vector<std::string> warnings;

 private:
  bool fail(int line, std::string what, std::string expected = {}, std::string found = {}) {
    err = {line, std::move(what), std::move(expected), std::move(found)};
    return false;
  }
  bool fail_binary() {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", lex_.bad_byte);
    return fail(lex_.bad_line, "binary data in a BVH file", "text", std::string("byte ") + hex);
  }
  bool next(Token* t) { return lex_.next(t) || fail_binary(); }
  bool add_joint(std::string_view name, int parent, bool end_site, int line);
  bool read_offset(int joint, int line);
  bool read_channels(int joint, int line);
  bool read_header_line(std::string_view line, int line_no, long long* frames, double* frame_time);
  void decode_row(const double* values, int frame);
  std::string joint_label(int j) const {
    return sk.end_site[j] ? "End Site of '" + sk.names[sk.parents[j]] + "'" : "joint '" + sk.names[j] + "'";
  }

  std::string_view text_;
  BvhReadOptions opt_;
  Lexer lex_;
  std::unordered_map<std::string_view, int> name_lines_;
  int value_count_ = 0;
  std::vector<std::string> end_site_names_;
};

bool BvhParser::add_joint(std::string_view name, int parent, bool end_site, int line) {
  if (static_cast<int>(sk.names.size()) >= opt_.max_joints)
    return fail(line, "too many joints", "at most " + std::to_string(opt_.max_joints), "more");
  if (!end_site) {
    if (name.empty()) return fail(line, "joint without a name", "a name after ROOT/JOINT", "end of line");
    const auto [it, fresh] = name_lines_.emplace(name, line);
    if (!fresh)
      return fail(line, "duplicate joint name " + quote(name) + " (first at line " + std::to_string(it->second) + ")",
                  "unique joint names", quote(name) + " twice");
  }
  sk.names.emplace_back(name);  // End Sites are named once the whole hierarchy is known
  sk.parents.push_back(parent);
  sk.rest_offsets.push_back({});
  sk.channels.emplace_back();
  sk.end_site.push_back(end_site);
  info.push_back({line, value_count_});
  return true;
}

bool BvhParser::read_offset(int joint, int line) {
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    Token t;
    if (!next(&t)) return false;
    std::string why;
    if (t.eof() || !parse_double(t.text, &v[k], &why))
      return fail(line, "bad OFFSET of " + joint_label(joint), "3 finite numbers",
                  t.eof() ? "end of file" : quote(t.text));
  }
  sk.rest_offsets[joint] = v;
  return true;
}

bool is_keyword(std::string_view t) {
  for (const char* k : {"JOINT", "End", "OFFSET", "CHANNELS", "MOTION", "ROOT", "{", "}"})
    if (iequals(t, k)) return true;
  return false;
}

bool BvhParser::read_channels(int joint, int line) {
  Token t;
  if (!next(&t)) return false;
  int count = -1;
  const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), count);
  if (t.eof() || r.ec != std::errc() || r.ptr != t.text.data() + t.text.size() || count < 0 || count > 6)
    return fail(t.eof() ? line : t.line, "bad CHANNELS count of " + joint_label(joint), "a count from 0 to 6",
                t.eof() ? "end of file" : quote(t.text));
  auto& chans = sk.channels[joint];
  for (int k = 0; k < count; ++k) {
    if (!next(&t)) return false;
    Channel c{};
    if (t.eof() || is_keyword(t.text))
      return fail(line, "CHANNELS of " + joint_label(joint) + " lists fewer names than its count",
                  std::to_string(count) + " channel names", std::to_string(k));
    if (!channel_from_name(std::string(t.text), &c))
      return fail(t.line, "bad channel name in " + joint_label(joint),
                  "Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation", quote(t.text));
    for (Channel seen : chans)
      if (seen == c)
        return fail(t.line, "channel listed twice in " + joint_label(joint), "each channel once", quote(t.text));
    chans.push_back(c);
  }
  value_count_ += count;
  return true;
}

bool BvhParser::parse_hierarchy() {
  // Binary files usually show a NUL or control byte early; say so rather than "not HIERARCHY".
  const size_t head = std::min<size_t>(text_.size(), 4096);
  for (size_t i = 0, line = 1; i < head; ++i) {
    const auto c = static_cast<unsigned char>(text_[i]);
    if (c == '\n') ++line;
    if (is_control(c)) {
      lex_.bad_line = static_cast<int>(line);
      lex_.bad_byte = c;
      return fail_binary();
    }
  }
  Token t;
  if (!next(&t)) return false;
  if (t.eof()) return fail(1, "empty file", "HIERARCHY", "end of file");
  if (!iequals(t.text, "HIERARCHY")) return fail(t.line, "not a BVH file", "HIERARCHY", quote(t.text));
  if (!next(&t)) return false;
  if (!iequals(t.text, "ROOT")) return fail(t.line, "missing ROOT", "ROOT", t.eof() ? "end of file" : quote(t.text));

  struct Open {
    int joint;
    bool has_offset;
    bool has_channels;
  };
  std::vector<Open> stack;
  // Opens a joint whose keyword was just read: name, then '{'. Some exporters put a name
  // after "End Site" too; like Blender, it is ignored.
  auto open = [&](bool end_site, int line) {
    std::string_view name;
    bool brace = false;
    if ((!end_site || !lex_.line_rest_starts_with('{')) && !lex_.rest_of_line(&name, &brace)) return fail_binary();
    if (end_site) name = {};
    const int parent = stack.empty() ? -1 : stack.back().joint;
    if (!add_joint(name, parent, end_site, line)) return false;
    const int j = static_cast<int>(sk.names.size()) - 1;
    if (!brace) {
      Token b;
      if (!next(&b)) return false;
      if (b.text != "{")
        return fail(b.eof() ? line : b.line, "missing '{' after " + (end_site ? std::string("End Site") : quote(name)),
                    "'{'", b.eof() ? "end of file" : quote(b.text));
    }
    stack.push_back({j, false, false});
    return true;
  };
  if (!open(false, t.line)) return false;

  while (!stack.empty()) {
    if (!next(&t)) return false;
    Open& top = stack.back();
    const int j = top.joint;
    if (t.eof() || iequals(t.text, "MOTION")) {
      return fail(t.line, joint_label(j) + " opened at line " + std::to_string(info[j].line) + " is not closed", "'}'",
                  t.eof() ? "end of file" : quote(t.text));
    } else if (t.text == "}") {
      if (!top.has_offset) return fail(t.line, joint_label(j) + " has no OFFSET", "OFFSET before '}'", "'}'");
      stack.pop_back();
    } else if (iequals(t.text, "OFFSET")) {
      if (top.has_offset) return fail(t.line, joint_label(j) + " has a second OFFSET", "one OFFSET", "another");
      top.has_offset = true;
      if (!read_offset(j, t.line)) return false;
    } else if (iequals(t.text, "CHANNELS")) {
      if (sk.end_site[j]) return fail(t.line, "End Site with CHANNELS", "only an OFFSET in an End Site", "CHANNELS");
      if (top.has_channels) return fail(t.line, joint_label(j) + " has a second CHANNELS", "one CHANNELS", "another");
      top.has_channels = true;
      if (!read_channels(j, t.line)) return false;
    } else if (iequals(t.text, "JOINT") || iequals(t.text, "End")) {
      const bool end_site = iequals(t.text, "End");
      if (sk.end_site[j]) return fail(t.line, "End Site with a child", "only an OFFSET in an End Site", quote(t.text));
      if (end_site) {
        Token s;
        if (!next(&s)) return false;
        if (!iequals(s.text, "Site")) return fail(t.line, "'End' not followed by 'Site'", "End Site", quote(s.text));
      }
      if (!open(end_site, t.line)) return false;
    } else if (iequals(t.text, "ROOT")) {
      return fail(t.line, "ROOT inside " + joint_label(j), "JOINT", "ROOT");
    } else {
      Channel c;
      if (top.has_channels && channel_from_name(std::string(t.text), &c))
        return fail(t.line, "CHANNELS of " + joint_label(j) + " lists more names than its count",
                    std::to_string(sk.channels[j].size()) + " channel names", "more");
      return fail(t.line, "unexpected token in " + joint_label(j), "OFFSET, CHANNELS, JOINT, End Site or '}'",
                  quote(t.text));
    }
  }

  if (!next(&t)) return false;
  if (t.eof()) return fail(t.line, "file ends after the hierarchy", "MOTION", "end of file");
  if (iequals(t.text, "ROOT")) return fail(t.line, "a second ROOT", "one skeleton per file, then MOTION", "ROOT");
  if (!iequals(t.text, "MOTION")) return fail(t.line, "unexpected token after the hierarchy", "MOTION", quote(t.text));
  if (!lex_.finish_line()) return fail(t.line, "text after MOTION", "a line break", "more text");

  // End Sites get "<parent>_End", numbered when that name is already taken.
  std::unordered_set<std::string> taken(sk.names.begin(), sk.names.end());
  for (size_t j = 0; j < sk.names.size(); ++j) {
    if (!sk.end_site[j]) continue;
    const std::string base = sk.names[sk.parents[j]] + "_End";
    std::string name = base;
    for (int k = 2; taken.count(name); ++k) name = base + std::to_string(k);
    taken.insert(name);
    sk.names[j] = name;
  }
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// "Frames: N" or "Frame Time: T", in any case and spacing ("Frame Time :", "FrameTime:").
bool BvhParser::read_header_line(std::string_view line, int line_no, long long* frames, double* frame_time) {
  size_t i = 0;
  std::string label;
  while (i < line.size() && (std::isalpha(static_cast<unsigned char>(line[i])) || is_space(line[i]))) {
    if (!is_space(line[i])) label += static_cast<char>(std::tolower(static_cast<unsigned char>(line[i])));
    ++i;
  }
  if (i < line.size() && line[i] == ':') ++i;
  const std::string_view value = trim(line.substr(i));
  if (label == "frames") {
    if (*frames >= 0) return fail(line_no, "a second Frames line", "one Frames line", quote(line));
    long long n = -1;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), n);
    if (value.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() || n < 0)
      return fail(line_no, "bad Frames count", "a whole number >= 0", quote(value));
    if (n > opt_.max_frames)
      return fail(line_no, "too many frames", "at most " + std::to_string(opt_.max_frames), std::to_string(n));
    *frames = n;
    return true;
  }
  if (label == "frametime") {
    if (*frame_time >= 0) return fail(line_no, "a second Frame Time line", "one Frame Time line", quote(line));
    std::string why;
    double t = 0;
    if (!parse_double(value, &t, &why))
      return fail(line_no, "bad Frame Time", "a finite number of seconds", quote(value));
    if (!(t > 0)) return fail(line_no, "Frame Time is not positive", "a time > 0 s", quote(value));
    *frame_time = t;
    return true;
  }
  return fail(line_no, "bad MOTION header", *frames < 0 ? "'Frames: N'" : "'Frame Time: T'", quote(trim(line)));
}

// q * (cos(a/2) + sin(a/2) e_axis), multiplied out for the three unit axes.
inline Quat times_axis(Quat q, int axis, double angle_deg) {
  if (angle_deg == 0) return q;  // common in files that list unused channels; saves a sincos
  const double half = angle_deg * (kPi / 360.0);
  const double c = std::cos(half), s = std::sin(half);
  switch (axis) {
    case 0:
      return {q.w * c - q.x * s, q.x * c + q.w * s, q.y * c + q.z * s, q.z * c - q.y * s};
    case 1:
      return {q.w * c - q.y * s, q.x * c - q.z * s, q.y * c + q.w * s, q.z * c + q.x * s};
    default:
      return {q.w * c - q.z * s, q.x * c + q.y * s, q.y * c - q.x * s, q.z * c + q.w * s};
  }
}

// Composes the rotation channels in file order (R = R_first * R_second * R_third), the same
// product as from_euler_deg, unrolled because it runs once per joint per frame.
// Rows arrive in order, so frame `frame` is appended (the arrays are reserved for all frames:
// sizing them up front would write every sample twice, and fault every page in before use).
void BvhParser::decode_row(const double* values, [[maybe_unused]] int frame) {
  const int n = static_cast<int>(sk.names.size());
  P2M_CHECK(motion.local_translations.size() == static_cast<size_t>(frame) * n, "rows are decoded in order");
  for (int j = 0; j < n; ++j) {
    Vec3 t = sk.rest_offsets[j];
    Quat q;
    const auto& chans = sk.channels[j];
    const double* v = values + info[j].first_value;
    for (size_t k = 0; k < chans.size(); ++k) {
      if (is_position(chans[k]))
        t[channel_axis(chans[k])] = v[k];
      else
        q = times_axis(q, channel_axis(chans[k]), v[k]);
    }
    motion.local_translations.push_back(t);
    motion.local_rotations.push_back(q);
  }
}

// Fast path for the plain decimals that fill BVH rows ("-36.5914"): at most 2^53 as an integer
// mantissa and at most 22 fraction digits, so one correctly rounded division gives exactly
// what from_chars would. Anything else (exponents, long mantissas, junk) returns false.
inline bool parse_plain_decimal(const char*& p, const char* end, double* out) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* s = p;
  bool negative = false;
  if (s < end && (*s == '-' || *s == '+')) negative = *s++ == '-';
  std::uint64_t m = 0;
  int digits = 0, frac = 0;
  while (s < end && static_cast<unsigned>(*s - '0') < 10 && digits < 19)
    m = m * 10 + static_cast<unsigned>(*s++ - '0'), ++digits;
  if (s < end && *s == '.') {
    ++s;
    while (s < end && static_cast<unsigned>(*s - '0') < 10 && digits < 19)
      m = m * 10 + static_cast<unsigned>(*s++ - '0'), ++digits, ++frac;
  }
  if (digits == 0 || m > (std::uint64_t{1} << 53) || frac > 22) return false;
  if (s < end && !is_space(*s) && *s != '\n') return false;  // exponent, 20th digit or junk
  const double v = static_cast<double>(m) / kPow10[frac];
  *out = negative ? -v : v;
  p = s;
  return true;
}

bool BvhParser::parse_motion() {
  const char* p = lex_.pos();
  const char* const end = text_.data() + text_.size();
  int line = lex_.line();
  long long frames = -1;
  double frame_time = -1;
  int frames_line = line;
  // Header: the first two non-blank lines, in either order.
  while (frames < 0 || frame_time < 0) {
    const char* s = p;
    while (p < end && *p != '\n') ++p;
    const std::string_view l = trim(std::string_view(s, static_cast<size_t>(p - s)));
    if (!l.empty() && frames < 0) frames_line = line;
    if (!l.empty() && !read_header_line(l, line, &frames, &frame_time)) return false;
    if (p == end) {
      if (frames < 0 || frame_time < 0)
        return fail(line, "MOTION header ends early", frames < 0 ? "'Frames: N'" : "'Frame Time: T'", "end of file");
      break;
    }
    ++p;
    ++line;
  }
  const int joints = static_cast<int>(sk.names.size());
  if (frames > 0 && value_count_ == 0)
    return fail(frames_line, "frames but no channels", "CHANNELS in the hierarchy", "none");
  if (static_cast<unsigned long long>(frames) * static_cast<unsigned long long>(joints) > opt_.max_samples)
    return fail(frames_line, "motion too large (frames x joints)", "at most " + std::to_string(opt_.max_samples),
                std::to_string(frames * joints));
  motion.frame_time_s = frame_time;
  motion.joint_count = joints;
  motion.frame_count = static_cast<int>(frames);
  const size_t samples = static_cast<size_t>(frames) * static_cast<size_t>(joints);
  motion.local_translations.reserve(samples);
  motion.local_rotations.reserve(samples);

  std::vector<double> row(static_cast<size_t>(value_count_));
  int f = 0;
  auto count_tokens = [&](const char* s) {
    int n = 0;
    while (s < end && *s != '\n') {
      while (s < end && is_space(*s)) ++s;
      if (s == end || *s == '\n') break;
      ++n;
      while (s < end && !is_space(*s) && *s != '\n') ++s;
    }
    return n;
  };
  while (p < end) {
    const char* row_start = p;
    int k = 0;
    bool extra = false;  // a value beyond the row's channels, or a row beyond Frames
    for (;;) {
      while (p < end && is_space(*p)) ++p;
      if (p == end || *p == '\n') break;
      if (k == value_count_ || f == frames) {
        extra = true;
        break;
      }
      double v;
      if (!parse_plain_decimal(p, end, &v)) {
        const char* tok = p;
        while (p < end && !is_space(*p) && *p != '\n') ++p;
        const std::string_view token(tok, static_cast<size_t>(p - tok));
        std::string why;
        if (!parse_double(token, &v, &why))
          return fail(line, "bad value in frame " + std::to_string(f) + " (" + why + ")", "a finite number",
                      quote(token));
      }
      row[k++] = v;
    }
    if (extra) {
      if (f == frames)
        return fail(line, "more frame rows than the Frames header declares", "Frames: " + std::to_string(frames),
                    "more rows");
      return fail(line, "wrong number of values in frame " + std::to_string(f), std::to_string(value_count_),
                  std::to_string(count_tokens(row_start)));
    }
    if (k > 0) {
      if (k != value_count_)
        return fail(line, "wrong number of values in frame " + std::to_string(f), std::to_string(value_count_),
                    std::to_string(k));
      decode_row(row.data(), f++);
      if (opt_.progress && (f & 255) == 0) opt_.progress->store(static_cast<float>(f) / static_cast<float>(frames), std::memory_order_relaxed);
    }
    if (p < end) {
      ++p;
      ++line;
    }
  }
  if (opt_.progress) opt_.progress->store(1.0f, std::memory_order_relaxed);
  if (f < frames)
    return fail(line, "truncated motion: the file ends after " + std::to_string(f) + " frame rows",
                std::to_string(frames) + " rows (Frames header)", std::to_string(f));
  if (frames == 0) {
    warnings.push_back("no frames; the rest pose is used as the one frame");
    motion.frame_count = 1;
    for (int j = 0; j < joints; ++j) {
      motion.local_translations.push_back(sk.rest_offsets[j]);
      motion.local_rotations.push_back(Quat{});
    }
  }
  return true;
}

std::string clip_name(const std::string& source) { return std::filesystem::path(source).stem().string(); }

}  // namespace

Result<Clip> parse_bvh(std::string_view text, const std::string& source, const BvhReadOptions& options) {
  if (text.size() > options.max_file_bytes)
    return Status::error(format_error(source, 0, "file too large",
                                      "at most " + std::to_string(options.max_file_bytes) + " bytes",
                                      std::to_string(text.size()) + " bytes"));
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM
  // Classic Mac line ends (CR only): read them as LF, on a copy, rather than as one long line.
  std::string lf;
  if (text.find('\n') == std::string_view::npos && text.find('\r') != std::string_view::npos) {
    lf.assign(text);
    for (char& c : lf)
      if (c == '\r') c = '\n';
    text = lf;
  }
  BvhParser parser(text, options);
  if (!parser.parse_hierarchy() || !parser.parse_motion()) {
    const ParseError& e = parser.err;
    return Status::error(escape_for_message(format_error(source, e.line, e.what, e.expected, e.found)));
  }
  // Skeleton and motion checks quote joint names, which come from the file: never print raw bytes.
  auto sk = Skeleton::build(std::move(parser.sk), source);
  if (!sk) return Status::error(escape_for_message(sk.message()));
  auto mo = Motion::build(std::move(parser.motion), *sk, source);
  if (!mo) return Status::error(escape_for_message(mo.message()));
  Result<Clip> out(Clip{source, clip_name(source), std::move(*sk), std::move(*mo)});
  out.warnings = std::move(parser.warnings);
  for (std::string& w : out.warnings) w = escape_for_message(w);
  return out;
}

// The file is mapped, not read: parsing straight from the page cache saves zeroing and copying
// a buffer the size of the file (a third of `p2m inspect`'s time on a 3 MB clip went there), and
// its pages are shared with the cache instead of doubled in this process.
Result<Clip> read_bvh_file(const std::string& path, const BvhReadOptions& options) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::error(format_error(path, 0, "cannot read file", "a readable BVH file", std::strerror(errno)));
  struct stat st {};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  if (!stat_ok || !S_ISREG(st.st_mode)) {
    const std::string why = !stat_ok ? std::strerror(errno) : S_ISDIR(st.st_mode) ? "Is a directory" : "not a regular file";
    ::close(fd);
    return Status::error(format_error(path, 0, "cannot read file", "a readable BVH file", why));
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > options.max_file_bytes) {
    ::close(fd);
    return Status::error(format_error(path, 0, "file too large",
                                      "at most " + std::to_string(options.max_file_bytes) + " bytes",
                                      std::to_string(size) + " bytes"));
  }
  if (size == 0) {
    ::close(fd);
    return parse_bvh({}, path, options);
  }
  void* map = ::mmap(nullptr, static_cast<size_t>(size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  const int map_errno = errno;
  ::close(fd);  // the mapping keeps the file open
  if (map == MAP_FAILED)
    return Status::error(format_error(path, 0, "cannot read file", std::to_string(size) + " bytes", std::strerror(map_errno)));
  ::madvise(map, static_cast<size_t>(size), MADV_SEQUENTIAL);
  auto clip = parse_bvh(std::string_view(static_cast<const char*>(map), static_cast<size_t>(size)), path, options);
  ::munmap(map, static_cast<size_t>(size));
  return clip;
}

}  // namespace p2m::engine
