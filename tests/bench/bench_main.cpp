// p2m-bench main: dispatches to the registered benchmark subcommands.
#include <cstdio>
#include <cstring>

#include "tests/bench/bench.h"

namespace p2m::bench {
std::vector<BenchEntry>& bench_table() {
  static std::vector<BenchEntry> table;
  return table;
}
}  // namespace p2m::bench

int main(int argc, char** argv) {
  using namespace p2m::bench;
  if (argc >= 2 && std::strcmp(argv[1], "--help") != 0) {
    for (const auto& b : bench_table())
      if (!std::strcmp(b.name, argv[1])) return b.fn(std::vector<std::string>(argv + 2, argv + argc));
    std::fprintf(stderr, "p2m-bench: unknown benchmark '%s'; expected one of the list in `p2m-bench --help`\n", argv[1]);
    return 2;
  }
  std::printf("usage: p2m-bench BENCHMARK [ARGS...]; each prints one JSON line\n");
  for (const auto& b : bench_table()) std::printf("  %-10s %s\n", b.name, b.usage);
  return argc >= 2 ? 0 : 2;
}
