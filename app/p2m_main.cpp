// p2m: the command-line face of the studio. Dispatches to the registered commands.
#include <cstdio>
#include <cstring>

#include "app/command.h"

#ifndef P2M_VERSION
#define P2M_VERSION "0.0.0"
#endif

namespace p2m::app {

std::vector<Command>& command_table() {
  static std::vector<Command> table;
  return table;
}

int report_error(const std::string& message) {
  std::fprintf(stderr, "p2m: %s\n", message.c_str());
  return 1;
}

}  // namespace p2m::app

using namespace p2m::app;

static void print_help() {
  std::printf("p2m %s: Pose2Motion Studio command line\n\nusage: p2m COMMAND [ARGS...]\n\ncommands:\n", P2M_VERSION);
  for (const auto& c : command_table()) std::printf("  %-10s %s\n", c.name.c_str(), c.summary.c_str());
  std::printf("\n  p2m COMMAND --help   the command's arguments and options\n  p2m --version\n");
}

static void print_command_help(const Command& c) {
  std::printf("usage: %s\n\n%s\n", c.usage.c_str(), c.summary.c_str());
  if (!c.options.empty()) std::printf("\noptions:\n");
  for (const auto& o : c.options)
    std::printf("  %-22s %s\n", (o.name + (o.takes_value ? " VALUE" : "")).c_str(), o.help.c_str());
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("p2m %s\n", P2M_VERSION);
    return 0;
  }
  const std::string name = argv[1];
  for (const auto& c : command_table()) {
    if (c.name != name) continue;
    std::vector<std::string> words(argv + 2, argv + argc);
    for (const auto& w : words)
      if (w == "--help" || w == "-h") {
        print_command_help(c);
        return 0;
      }
    auto args = parse_args(words, c.options, c.name);
    if (!args) return report_error(args.message() + " (see `p2m " + c.name + " --help`)");
    return c.run(*args);
  }
  return report_error("unknown command '" + name + "'; expected one of the commands in `p2m --help`");
}
