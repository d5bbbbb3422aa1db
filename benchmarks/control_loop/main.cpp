// Control-loop benchmark: equivalence checks first (a mismatch exits 1 before anything is
// timed), then allocation probes, then Google Benchmark.
//
//   control_loop_bench [--check-cycles=N] [--skip-check] [--only-variant=generated] [benchmark flags...]
//   control_loop_bench --profile=omniquad/active/generated [--profile-cycles=N]  (for callgrind)
//   control_loop_bench --paced=CYCLES [--pace-us=2000] [--only-variant=...]  (paced.hpp; not pinned)
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "harness.hpp"
#include "robots.inc"  // MULINEX_BENCH_ROBOTS(X): X(omnicar) X(omniquad) ...

#define MULINEX_DECLARE(robot) void register_##robot();
MULINEX_BENCH_ROBOTS(MULINEX_DECLARE)
#undef MULINEX_DECLARE

int main(int argc, char ** argv)
{
  std::size_t cycles = 200000;
  bool skip_check = false;
  std::string profile;  // run only this benchmark's loop, outside Google Benchmark
  int profile_cycles = 100000;
  int paced_cycles = 0;  // --paced: the paced runs only
  std::vector<char *> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--check-cycles=", 15) == 0) {
      cycles = std::strtoull(argv[i] + 15, nullptr, 10);
    } else if (std::strncmp(argv[i], "--profile=", 10) == 0) {
      profile = argv[i] + 10;
    } else if (std::strncmp(argv[i], "--profile-cycles=", 17) == 0) {
      profile_cycles = std::atoi(argv[i] + 17);
    } else if (std::strncmp(argv[i], "--paced=", 8) == 0) {
      paced_cycles = std::atoi(argv[i] + 8);
    } else if (std::strncmp(argv[i], "--pace-us=", 10) == 0) {
      bench::pace_ns() = static_cast<std::int64_t>(std::atoll(argv[i] + 10)) * 1000;
    } else if (std::strncmp(argv[i], "--only-variant=", 15) == 0) {
      bench::only_variant() = argv[i] + 15;
      skip_check = true;
    } else if (std::strcmp(argv[i], "--skip-check") == 0) {
      skip_check = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
#define MULINEX_REGISTER(robot) register_##robot();
  MULINEX_BENCH_ROBOTS(MULINEX_REGISTER)
#undef MULINEX_REGISTER

  if (paced_cycles > 0) {
    for (const auto & probe : bench::paced_probes()) {
      const bench::PacedResult r = probe.run(paced_cycles, bench::pace_ns());
      std::printf("PACED %s median_ns=%.1f p90_ns=%.1f p99_ns=%.1f mean_ns=%.1f "
                  "messages_per_cycle=%.3f allocs_per_cycle=%.3f cycles=%d pace_ns=%lld\n",
                  probe.name.c_str(), r.median_ns, r.p90_ns, r.p99_ns, r.mean_ns,
                  r.messages_per_cycle, r.allocs_per_cycle, paced_cycles,
                  static_cast<long long>(bench::pace_ns()));
      std::fflush(stdout);
    }
    return 0;
  }
  if (!profile.empty()) {
    for (const auto & probe : bench::alloc_probes()) {
      if (probe.name == profile) {
        std::printf("PROFILE %s cycles=%d allocs_per_cycle=%.3f\n", profile.c_str(), profile_cycles,
                    probe.run(profile_cycles));
        return 0;
      }
    }
    std::printf("no benchmark named %s\n", profile.c_str());
    return 2;
  }
  if (!skip_check) {
    bool all = true;  // every check runs: each failure is reported
    for (const auto & check : bench::checks()) {
      if (!check.run(cycles)) {
        std::printf("FAILED %s: outputs differ; nothing timed\n", check.name.c_str());
        all = false;
      }
    }
    if (!all) {
      return 1;
    }
  }
  for (const auto & probe : bench::alloc_probes()) {
    std::printf("ALLOC %s %.3f\n", probe.name.c_str(), probe.run(10000));
  }
  std::fflush(stdout);
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) {
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
