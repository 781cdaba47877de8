// The p2m command table: each command lives in its own cmd_*.cpp and registers itself here.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace p2m::app {

// What a declared command runs after a successful parse; returns the exit code and prints its
// own errors via report_error.
using CommandRun = std::function<int()>;

struct Command {
  std::string name;
  std::string summary;  // one line for `p2m --help`
  std::string usage;    // the first line of `p2m NAME --help`
  std::string details;  // more of `p2m NAME --help`, after the options (may be empty)
  // Declares the command's arguments and options on `cli`, bound to state that the returned
  // CommandRun owns and reads once the words are parsed.
  CommandRun (*declare)(CLI::App& cli);
};

std::vector<Command>& command_table();

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { command_table().push_back(std::move(c)); }
};

// The one way commands show a failure: `p2m: <message>` on stderr. Returns the exit code 1.
int report_error(const std::string& message);

}  // namespace p2m::app
