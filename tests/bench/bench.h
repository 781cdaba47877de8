// p2m-bench: one executable, a subcommand per benchmark, each printing one JSON line.
// A benchmark file registers itself with P2M_BENCH(name, usage, function), and says what it
// measures (units, configuration, the peer to compare with) with P2M_BENCH_HELP(name, text),
// which `p2m-bench NAME --help` prints instead of running it.
#pragma once

#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <string>
#include <vector>

namespace p2m::bench {

using BenchFn = int (*)(const std::vector<std::string>& args);  // returns the exit code

struct BenchEntry {
  const char* name;
  const char* usage;
  BenchFn fn;
};
std::vector<BenchEntry>& bench_table();

struct BenchHelp {
  const char* name;
  const char* text;
};
std::vector<BenchHelp>& bench_help_table();

struct BenchRegistrar {
  BenchRegistrar(const char* name, const char* usage, BenchFn fn) { bench_table().push_back({name, usage, fn}); }
};

struct BenchHelpRegistrar {
  BenchHelpRegistrar(const char* name, const char* text) { bench_help_table().push_back({name, text}); }
};

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Process CPU time (user + system, all threads), seconds: on a shared machine it tells load apart from work.
inline double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// CPU time of the calling thread alone, seconds.
inline double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace p2m::bench

#define P2M_BENCH_CAT2(a, b) a##b
#define P2M_BENCH_CAT(a, b) P2M_BENCH_CAT2(a, b)
#define P2M_BENCH(name, usage, fn) \
  static ::p2m::bench::BenchRegistrar P2M_BENCH_CAT(p2m_bench_registrar_, __LINE__)(name, usage, fn)
#define P2M_BENCH_HELP(name, text) \
  static ::p2m::bench::BenchHelpRegistrar P2M_BENCH_CAT(p2m_bench_help_registrar_, __LINE__)(name, text)
