// The settings file: one `key = value` per line, `#` comments, `recent` repeated in order.
#include "app/studio/settings.h"

#include "engine/atomic_file.h"
#include "retarget/config.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace p2m::studio {

void Settings::add_recent(const std::string& path) {
  if (path.empty()) return;
  std::erase(recent, path);
  recent.insert(recent.begin(), path);
  if (recent.size() > kMaxRecent) recent.resize(kMaxRecent);
}

std::string default_settings_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  std::string base;
  if (xdg && *xdg) {
    base = xdg;
  } else {
    const char* home = std::getenv("HOME");
    base = std::string(home && *home ? home : ".") + "/.config";
  }
  return base + "/p2m-studio/studio.ini";
}

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool parse_int(const std::string& v, int lo, int hi, int* out) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || errno || x < lo || x > hi) return false;
  *out = static_cast<int>(x);
  return true;
}

bool parse_double(const std::string& v, double lo, double hi, double* out) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || errno || !(x >= lo && x <= hi)) return false;
  *out = x;
  return true;
}

bool parse_bool(const std::string& v, bool* out) {
  if (v == "1" || v == "true") return *out = true, true;
  if (v == "0" || v == "false") return *out = false, true;
  return false;
}

}  // namespace

Result<Settings> load_settings(const std::string& path) {
  Settings s;
  std::ifstream in(path);
  if (!in) {
    if (!std::filesystem::exists(path)) return s;  // first run
    return Status::error(format_error(path, 0, "cannot read the settings file", "a readable file", "open failed"));
  }
  std::vector<std::string> warnings;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos)
      return Status::error(format_error(path, line_no, "bad settings line", "key = value", "'" + line + "'"));
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    bool ok = true;
    if (key == "source") s.source_path = value;
    else if (key == "target") s.target_path = value;
    else if (key == "recent") { if (!value.empty() && s.recent.size() < Settings::kMaxRecent) s.recent.push_back(value); }
    else if (key == "window_width") ok = parse_int(value, 320, 16384, &s.window_width);
    else if (key == "window_height") ok = parse_int(value, 240, 16384, &s.window_height);
    else if (key == "left_width") ok = parse_int(value, 120, 4000, &s.left_width);
    else if (key == "right_width") ok = parse_int(value, 120, 4000, &s.right_width);
    else if (key == "bottom_height") ok = parse_int(value, 100, 4000, &s.bottom_height);
    else if (key == "loop") ok = parse_bool(value, &s.loop);
    else if (key == "speed") ok = parse_double(value, 0.05, 8.0, &s.speed);
    else if (key == "variant") {
      retarget::Variant v;
      ok = retarget::variant_from_name(value, &v);
      if (ok) s.variant = value;
    }
    else if (key == "train_steps") ok = parse_int(value, 1, 10000000, &s.train_steps);
    else if (key == "compute_threads") ok = parse_int(value, 0, 64, &s.compute_threads);
    else if (key == "batch_size") ok = parse_int(value, 0, 4096, &s.batch_size);
    else if (key == "window") ok = parse_int(value, 0, 100000, &s.window);
    else if (key == "preview_every") ok = parse_int(value, 1, 100000, &s.preview_every);
    else if (key == "model") s.model_path = value;
    else if (key == "export") s.export_path = value;
    else if (key == "screenshot") s.screenshot_path = value;
    else if (key == "source_drop") s.source_drop.push_back(value);
    else if (key == "target_drop") s.target_drop.push_back(value);
    else if (key == "source_ee" || key == "target_ee") {
      ok = value.find('=') != std::string::npos && value.find('=') > 0 && value.back() != '=';
      (key == "source_ee" ? s.source_ee : s.target_ee).push_back(value);
    }
    else warnings.push_back(format_error(path, line_no, "unknown setting '" + key + "' skipped"));
    if (!ok) return Status::error(format_error(path, line_no, "bad value for '" + key + "'", "a valid value", "'" + value + "'"));
  }
  Result<Settings> r(std::move(s));
  r.warnings = std::move(warnings);
  return r;
}

Status save_settings(const std::string& path, const Settings& s) {
  std::error_code ec;
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  std::ostringstream o;
  o << "# p2m-studio settings (rewritten on exit)\n";
  o << "source = " << s.source_path << "\n";
  o << "target = " << s.target_path << "\n";
  for (const std::string& r : s.recent) o << "recent = " << r << "\n";
  o << "window_width = " << s.window_width << "\nwindow_height = " << s.window_height << "\n";
  o << "left_width = " << s.left_width << "\nright_width = " << s.right_width << "\nbottom_height = " << s.bottom_height << "\n";
  o << "loop = " << (s.loop ? 1 : 0) << "\nspeed = " << s.speed << "\n";
  o << "variant = " << s.variant << "\ntrain_steps = " << s.train_steps << "\ncompute_threads = " << s.compute_threads
    << "\npreview_every = " << s.preview_every << "\nbatch_size = " << s.batch_size << "\nwindow = " << s.window << "\n";
  o << "model = " << s.model_path << "\nexport = " << s.export_path << "\nscreenshot = " << s.screenshot_path << "\n";
  for (const std::string& v : s.source_drop) o << "source_drop = " << v << "\n";
  for (const std::string& v : s.target_drop) o << "target_drop = " << v << "\n";
  for (const std::string& v : s.source_ee) o << "source_ee = " << v << "\n";
  for (const std::string& v : s.target_ee) o << "target_ee = " << v << "\n";
  return engine::write_file_atomically(path, o.str());
}

}  // namespace p2m::studio
