// The p2m command table: each command lives in its own cmd_*.cpp and registers itself here.
#pragma once

#include <string>
#include <vector>

#include "app/args.h"

namespace p2m::app {

struct Command {
  std::string name;
  std::string summary;   // one line for `p2m --help`
  std::string usage;     // `p2m NAME --help`
  std::vector<OptionSpec> options;
  int (*run)(const Args& args);  // returns the exit code; prints its own errors via report_error
};

std::vector<Command>& command_table();

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { command_table().push_back(std::move(c)); }
};

// The one way commands show a failure: `p2m: <message>` on stderr. Returns the exit code 1.
int report_error(const std::string& message);

}  // namespace p2m::app
