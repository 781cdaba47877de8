// How every command line of the project (the p2m commands, p2m-studio) is set up with CLI11, and
// how its failures read: help that starts with the usage, and one error line naming the option.
#pragma once

#include <string>

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace p2m::app {

// Before the options are declared: `usage: <usage>`, the description, the arguments and options
// (with `--help`), then `details` (longer text, may be empty).
void set_help_layout(CLI::App& app, const std::string& usage, const std::string& details = "");

// After the options are declared: a flag takes no value (`--json=x` is an error), and a value
// option refuses an option word as its value (`--out --steps 3` is a missing value, not a file
// named --steps), as CLI11 would otherwise take any word that follows.
void refuse_option_words_as_values(CLI::App& app);

// The one line a failed parse shows (without the program's name): the command, what is wrong
// and what was expected, then `(see `PROGRAM COMMAND --help`)`. `app` is the program's root.
std::string parse_error_line(const CLI::App& app, const CLI::ParseError& error);

}  // namespace p2m::app
