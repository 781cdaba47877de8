// p2m-bench main: dispatches to the registered benchmark subcommands; `NAME --help` describes one.
#include <cstdio>
#include <cstring>
#include <string>

#include "tests/bench/bench.h"

namespace p2m::bench {
std::vector<BenchEntry>& bench_table() {
  static std::vector<BenchEntry> table;
  return table;
}
std::vector<BenchHelp>& bench_help_table() {
  static std::vector<BenchHelp> table;
  return table;
}
}  // namespace p2m::bench

namespace {

using namespace p2m::bench;

bool is_help(const char* a) { return !std::strcmp(a, "--help") || !std::strcmp(a, "-h"); }

const char* help_of(const char* name) {
  for (const auto& h : bench_help_table())
    if (!std::strcmp(h.name, name)) return h.text;
  return nullptr;
}

void print_list() {
  std::printf("usage: p2m-bench BENCHMARK [ARGS...]; each prints one JSON line\n"
              "       p2m-bench BENCHMARK --help   what it measures and its options\n");
  for (const auto& b : bench_table()) std::printf("  %-10s %s\n", b.name, b.usage);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || is_help(argv[1])) {
    print_list();
    return argc >= 2 ? 0 : 2;
  }
  for (const auto& b : bench_table()) {
    if (std::strcmp(b.name, argv[1]) != 0) continue;
    // --help anywhere among its arguments describes the benchmark and runs nothing.
    for (int i = 2; i < argc; ++i)
      if (is_help(argv[i])) {
        const char* text = help_of(b.name);
        std::printf("usage: p2m-bench %s %s\n\n%s\n", b.name, b.usage, text ? text : "(no description registered)");
        return 0;
      }
    return b.fn(std::vector<std::string>(argv + 2, argv + argc));
  }
  std::fprintf(stderr, "p2m-bench: unknown benchmark '%s'; expected one of the list in `p2m-bench --help`\n", argv[1]);
  return 2;
}
