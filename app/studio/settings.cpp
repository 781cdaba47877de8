// The settings file: one JSON object (nlohmann-json), a key per setting, lists as arrays.
// Dear ImGui's own .ini handler was the other candidate; it needs an ImGui context (settings are
// read before the window exists, and by tests without one) and hands over raw lines to parse.
#include "app/studio/settings.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>

#include <nlohmann/json.hpp>

#include "engine/atomic_file.h"
#include "retarget/config.h"

namespace p2m::studio {

using Json = nlohmann::ordered_json;  // the file lists the settings in the order below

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
  return base + "/p2m-studio/studio.json";
}

namespace {

bool is_end_effector(const std::string& v) {
  const size_t eq = v.find('=');
  return eq != std::string::npos && eq > 0 && eq + 1 < v.size();
}

bool is_variant(const std::string& v) {
  retarget::Variant unused;
  return retarget::variant_from_name(v, &unused);
}

// Every setting once: its key, its field and the values it takes. Reading and writing both walk
// this list, so a new setting is one line here. `S` is Settings or const Settings.
template <class S, class Visitor>
void each_setting(S& s, Visitor& v) {
  v.text("source", s.source_path);
  v.text("target", s.target_path);
  v.texts("recent", s.recent);
  v.integer("window_width", s.window_width, 320, 16384);
  v.integer("window_height", s.window_height, 240, 16384);
  v.integer("left_width", s.left_width, 120, 4000);
  v.integer("right_width", s.right_width, 120, 4000);
  v.integer("bottom_height", s.bottom_height, 100, 4000);
  v.boolean("loop", s.loop);
  v.number("speed", s.speed, 0.05, 8.0);
  v.text("variant", s.variant, is_variant, retarget::variant_choices());
  v.integer("train_steps", s.train_steps, 1, 10000000);
  v.integer("compute_threads", s.compute_threads, 0, 64);
  v.integer("preview_every", s.preview_every, 1, 100000);
  v.integer("batch_size", s.batch_size, 0, 4096);
  v.integer("window", s.window, 0, 100000);
  v.text("model", s.model_path);
  v.text("export", s.export_path);
  v.text("screenshot", s.screenshot_path);
  v.texts("source_drop", s.source_drop);
  v.texts("target_drop", s.target_drop);
  v.texts("source_ee", s.source_ee, is_end_effector, "ROLE=JOINT strings");
  v.texts("target_ee", s.target_ee, is_end_effector, "ROLE=JOINT strings");
}

using TextCheck = bool (*)(const std::string&);
bool any_text(const std::string&) { return true; }

struct Writer {
  Json j;
  void text(const char* key, const std::string& v, TextCheck = any_text, const std::string& = {}) { j[key] = v; }
  void texts(const char* key, const std::vector<std::string>& v, TextCheck = any_text, const std::string& = {}) { j[key] = v; }
  void integer(const char* key, int v, int, int) { j[key] = v; }
  void number(const char* key, double v, double, double) { j[key] = v; }
  void boolean(const char* key, bool v) { j[key] = v; }
};

// Takes each known key that holds an acceptable value; anything else keeps its default and is
// noted in `problems` ("'speed' (expected a number in [0.05, 8], found 9)").
struct Reader {
  const Json& j;
  std::vector<std::string> problems;

  const Json* find(const char* key) const {
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }
  void refuse(const char* key, const Json& v, const std::string& expected) {
    problems.push_back("'" + std::string(key) + "' (expected " + expected + ", found " +
                       v.dump(-1, ' ', false, Json::error_handler_t::replace) + ")");
  }
  void text(const char* key, std::string& out, TextCheck ok = any_text, const std::string& expected = "a string") {
    const Json* v = find(key);
    if (!v) return;
    if (v->is_string() && ok(v->get<std::string>())) out = v->get<std::string>();
    else refuse(key, *v, expected);
  }
  void texts(const char* key, std::vector<std::string>& out, TextCheck ok = any_text, const std::string& expected = "strings") {
    const Json* v = find(key);
    if (!v) return;
    if (!v->is_array()) return refuse(key, *v, "a list of " + expected);
    std::vector<std::string> values;
    for (const Json& e : *v) {
      if (!e.is_string() || !ok(e.get<std::string>())) return refuse(key, *v, "a list of " + expected);
      if (!e.get<std::string>().empty()) values.push_back(e.get<std::string>());
    }
    out = std::move(values);
  }
  void integer(const char* key, int& out, int lo, int hi) {
    const Json* v = find(key);
    if (!v) return;
    if (v->is_number_integer() && v->get<double>() >= lo && v->get<double>() <= hi) out = static_cast<int>(v->get<double>());
    else refuse(key, *v, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  void number(const char* key, double& out, double lo, double hi) {
    const Json* v = find(key);
    if (!v) return;
    char range[64];
    std::snprintf(range, sizeof range, "a number in [%g, %g]", lo, hi);
    if (v->is_number() && v->get<double>() >= lo && v->get<double>() <= hi) out = v->get<double>();
    else refuse(key, *v, range);
  }
  void boolean(const char* key, bool& out) {
    const Json* v = find(key);
    if (!v) return;
    if (v->is_boolean()) out = v->get<bool>();
    else refuse(key, *v, "true or false");
  }
};

// The line of byte `offset` in `text`, for a parse error's message.
int line_at(const std::string& text, size_t offset) {
  const auto end = text.begin() + static_cast<std::ptrdiff_t>(std::min(offset, text.size()));
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

}  // namespace

LoadedSettings load_settings(const std::string& path) {
  LoadedSettings out;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (std::filesystem::exists(path))
      out.warnings.push_back(format_error(path, 0, "cannot read the settings file; using the defaults", "a readable file", "open failed"));
    return out;  // no file yet: the first run
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Json j;
  try {
    j = Json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const Json::parse_error& e) {
    out.warnings.push_back(format_error(path, line_at(text, e.byte), "not a settings file; using the defaults",
                                        "a JSON object", "invalid JSON"));
    return out;
  } catch (const Json::exception& e) {  // e.g. a number too large for a double
    out.warnings.push_back(format_error(path, 0, "not a settings file; using the defaults", "a JSON object", e.what()));
    return out;
  }
  if (!j.is_object()) {
    out.warnings.push_back(format_error(path, 0, "not a settings file; using the defaults", "a JSON object",
                                        std::string("a JSON ") + j.type_name()));
    return out;
  }
  Reader reader{j, {}};
  each_setting(out.settings, reader);
  if (out.settings.recent.size() > Settings::kMaxRecent) out.settings.recent.resize(Settings::kMaxRecent);
  Writer known;
  each_setting(std::as_const(out.settings), known);
  for (const auto& [key, value] : j.items())
    if (!known.j.contains(key)) reader.problems.push_back("'" + key + "' (unknown, skipped)");
  if (!reader.problems.empty()) {
    std::string list;
    for (const std::string& p : reader.problems) list += (list.empty() ? "" : "; ") + p;
    out.warnings.push_back(format_error(path, 0, "settings skipped, their defaults kept: " + list));
  }
  return out;
}

Status save_settings(const std::string& path, const Settings& settings) {
  std::error_code ec;
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  Writer w;
  each_setting(settings, w);
  // A path that is not UTF-8 is written with U+FFFD rather than failing the whole file.
  return engine::write_file_atomically(path, w.j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
}

}  // namespace p2m::studio
