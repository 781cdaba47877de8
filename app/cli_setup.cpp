// The CLI11 conventions shared by p2m and p2m-studio: help layout and error lines.
#include "app/cli_setup.h"

#include <CLI/CLI.hpp>

namespace p2m::app {
namespace {

// Help as the project has always printed it: the usage line first, in our own words (it says
// which options go together, which CLI11's generated `[OPTIONS]` cannot).
class UsageFirstFormatter : public CLI::Formatter {
 public:
  explicit UsageFirstFormatter(std::string usage) : usage_(std::move(usage)) {
    label("Positionals", "arguments");
    label("REQUIRED", "(required)");
    column_width(26);
  }
  std::string make_usage(const CLI::App*, std::string) const override { return "usage: " + usage_ + "\n"; }
  // `--steps N`, `--source CLIP ... (required)`: the value's name, `...` when one occurrence takes
  // several words; which options exclude each other the descriptions say in words.
  std::string make_option_opts(const CLI::Option* o) const override {
    std::string out;
    if (o->get_positional()) return out;  // its name is the value's name; the usage says if it is optional
    if (o->get_expected_max() != 0 && !o->get_type_name().empty()) out += " " + o->get_type_name();
    if (o->get_allow_extra_args() && o->get_expected_max() > 1) out += " ...";
    if (o->get_required()) out += " " + get_label("REQUIRED");
    return out;
  }
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    std::string out = make_usage(app, name);
    if (!app->get_description().empty()) out += "\n" + app->get_description() + "\n";
    out += make_positionals(app) + make_groups(app, mode) + make_subcommands(app, mode);
    if (!app->get_footer().empty()) out += "\n" + app->get_footer() + "\n";
    return out;
  }

 private:
  std::string usage_;
};

bool looks_like_option(const std::string& word) {
  return word.size() > 1 && word[0] == '-' && !(word[1] >= '0' && word[1] <= '9') && word[1] != '.';
}

// The option an ArgumentMismatch is about: CLI11 starts those messages with the option's name
// (`--steps: 1 required N missing`), or with its bare long name for a flag (`json was given a
// disallowed flag override`).
const CLI::Option* option_named_in(const CLI::App& command, const std::string& message) {
  const CLI::Option* best = nullptr;
  size_t best_length = 0;
  for (const CLI::Option* o : command.get_options()) {
    std::vector<std::string> names = o->get_lnames();
    names.push_back(o->get_name());
    for (const std::string& name : names) {
      const bool starts = message.compare(0, name.size(), name) == 0 &&
                          (message.size() == name.size() || message[name.size()] == ':' || message[name.size()] == ' ');
      if (starts && name.size() > best_length) best = o, best_length = name.size();
    }
  }
  return best;
}

std::string extras_message(const CLI::App& app, const CLI::App& command) {
  std::vector<std::string> extras = command.remaining();
  if (extras.empty()) extras = app.remaining(true);
  if (extras.empty()) return "unexpected arguments";
  const std::string& word = extras.front();
  if (looks_like_option(word)) return "unknown option '" + word.substr(0, word.find('=')) + "'";
  if (&command == &app && !app.get_subcommands({}).empty())
    return "unknown command '" + word + "'";
  std::string positionals;
  for (const CLI::Option* o : command.get_options([](const CLI::Option* o) { return o->get_positional(); }))
    positionals += (positionals.empty() ? "" : " ") + o->get_name();
  return "unexpected argument '" + word + "'; expected " + (positionals.empty() ? "options only" : positionals + " and options");
}

// `--steps: missing value; ...`, `--steps: given 2 times; ...`, `--json: takes no value; ...`:
// the shape of a validator's message. Empty when the option cannot be told.
std::string mismatch_message(const CLI::App& command, const std::string& what) {
  const CLI::Option* o = option_named_in(command, what);
  if (!o) return {};
  const std::string name = o->get_name();
  if (o->get_expected_max() == 0) return name + ": takes no value; expected " + name + " alone";
  if (o->count() > 1 && o->get_expected_max() == 1) return name + ": given " + std::to_string(o->count()) + " times; expected once";
  return name + ": missing value; expected " + o->get_type_name() + ", found nothing";
}

}  // namespace

void set_help_layout(CLI::App& app, const std::string& usage, const std::string& details) {
  app.formatter(std::make_shared<UsageFirstFormatter>(usage));
  app.option_defaults()->group("options");
  app.set_help_flag("-h,--help", "print this help");
  app.footer(details);  // a subcommand would otherwise inherit the program's
}

void refuse_option_words_as_values(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    if (o->get_expected_max() == 0) {
      o->disable_flag_override();
    } else if (!o->get_positional()) {
      const std::string type = o->get_type_name();
      o->check(CLI::Validator(
          [type](std::string& v) {
            return v.rfind("--", 0) == 0 && v.size() > 2 ? "missing value; expected " + type + ", found the option '" + v + "'"
                                                         : std::string();
          },
          ""));
    }
  }
}

std::string parse_error_line(const CLI::App& app, const CLI::ParseError& error) {
  const std::vector<CLI::App*> chosen = app.get_subcommands();
  const CLI::App& command = chosen.empty() ? app : *chosen.front();
  const std::string name = &command == &app ? app.get_name() : app.get_name() + " " + command.get_name();
  const std::string place = &command == &app ? "" : command.get_name() + ": ";
  // A message about one option starts with it (`--steps: bad value; ...`, the validators' shape);
  // any other names the command it is about.
  std::string what = error.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
    what = place + extras_message(app, command);
  } else if (dynamic_cast<const CLI::ArgumentMismatch*>(&error)) {
    const std::string about_option = mismatch_message(command, what);
    what = about_option.empty() ? place + what : about_option;
  } else if (!dynamic_cast<const CLI::ValidationError*>(&error)) {
    what = place + what;
  }
  for (char& c : what)
    if (c == '\n') c = ' ';
  return what + " (see `" + name + " --help`)";
}

}  // namespace p2m::app
