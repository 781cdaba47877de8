// p2m: the command-line face of the studio. One CLI11 subcommand per registered command.
#include <cstdio>
#include <cstring>

#include <CLI/CLI.hpp>

#include "app/cli_setup.h"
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

int main(int argc, char** argv) {
  CLI::App cli("Pose2Motion Studio command line (p2m " P2M_VERSION ")", "p2m");
  set_help_layout(cli, "p2m COMMAND [ARGS...]",
                  "  p2m COMMAND --help   the command's arguments and options\n  p2m --version");
  cli.set_version_flag("--version", "p2m " P2M_VERSION, "print the version");
  cli.require_subcommand(0, 1);  // one command; a later word named like a command is a file
  // Only the command named by the first word declares its options: declaring every command's
  // (each CLI11 option builds strings and functions) took more of a `p2m --version` than the rest
  // of the start-up. The program's help lists commands by name and summary, which stay declared.
  std::string chosen;  // the first word that is not an option (`p2m --help inspect` too)
  for (int i = 1; i < argc && chosen.empty(); ++i)
    if (argv[i][0] != '-') chosen = argv[i];
  std::vector<std::pair<CLI::App*, CommandRun>> commands;
  for (const Command& c : command_table()) {
    CLI::App* sub = cli.add_subcommand(c.name, c.summary);
    sub->group("commands");
    if (c.name != chosen) continue;
    set_help_layout(*sub, c.usage, c.details);
    commands.emplace_back(sub, c.declare(*sub));
    refuse_option_words_as_values(*sub);
  }
  refuse_option_words_as_values(cli);
  if (argc < 2 || !std::strcmp(argv[1], "help")) {
    std::printf("%s", cli.help().c_str());
    return argc < 2 ? 2 : 0;
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", cli.help().c_str());  // the chosen command's help, or the program's
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::printf("%s\n", e.what());
    return 0;
  } catch (const CLI::ParseError& e) {
    return report_error(parse_error_line(cli, e));
  }
  for (auto& [sub, run] : commands)
    if (sub->parsed()) return run();
  std::printf("%s", cli.help().c_str());  // options but no command (`p2m --`)
  return 2;
}
