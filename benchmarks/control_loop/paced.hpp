// The cycle as the controller_manager times it (--paced): one update() per period of the
// controller's rate, the thread asleep in between as the controller_manager's is, each update()
// timed with the steady clock around it (what `<controller>.stats/execution_time` measures),
// the publisher threads on the other cores (the robot's real-time thread has a core of its own):
// so that every publisher thread has published and gone back to waiting when the next cycle
// comes, which is where a wake-up costs what it costs. The back-to-back timing of harness.hpp
// keeps the publisher threads busy instead, so realtime_tools' try-lock fails and skips
// messages; here every topic is published at its rate, counted.
#ifndef MULINEX_BENCH__PACED_HPP_
#define MULINEX_BENCH__PACED_HPP_

#include <dirent.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"

namespace bench
{
struct PacedResult
{
  double median_ns = 0.0, p90_ns = 0.0, p99_ns = 0.0, mean_ns = 0.0;
  double messages_per_cycle = 0.0;  // published by the thread(s) over the timed cycles
  double allocs_per_cycle = 0.0;
};

struct PacedProbe
{
  std::string name;  // <robot>/paced/<variant>
  std::function<PacedResult(int cycles, std::int64_t pace_ns)> run;
};

inline std::vector<PacedProbe> & paced_probes()
{
  static std::vector<PacedProbe> all;
  return all;
}

/// The period the publisher threads of the paced run wake at (the controller's rate).
inline std::int64_t & pace_ns()
{
  static std::int64_t ns = 2000000;  // 500 Hz, kCycle
  return ns;
}

/// This thread on `cpu`, every other thread of the process on the other CPUs it may use.
inline void separate_cores(int cpu)
{
  cpu_set_t all;
  CPU_ZERO(&all);
  if (sched_getaffinity(0, sizeof(all), &all) != 0 || CPU_COUNT(&all) < 2) {
    return;  // one CPU: nothing to separate
  }
  cpu_set_t others = all;
  CPU_CLR(cpu, &others);
  cpu_set_t mine;
  CPU_ZERO(&mine);
  CPU_SET(cpu, &mine);
  const pid_t self = static_cast<pid_t>(syscall(SYS_gettid));
  sched_setaffinity(self, sizeof(mine), &mine);
  if (DIR * tasks = opendir("/proc/self/task")) {
    while (const dirent * e = readdir(tasks)) {
      const pid_t tid = static_cast<pid_t>(std::atoi(e->d_name));
      if (tid > 0 && tid != self) {
        sched_setaffinity(tid, sizeof(others), &others);
      }
    }
    closedir(tasks);
  }
}

/// The last CPU this process may use (the first is where most interrupts land).
inline int last_cpu()
{
  cpu_set_t all;
  CPU_ZERO(&all);
  int last = 0;
  if (sched_getaffinity(0, sizeof(all), &all) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      last = CPU_ISSET(c, &all) ? c : last;
    }
  }
  return last;
}

inline double percentile(std::vector<double> sorted, double q)
{
  std::sort(sorted.begin(), sorted.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1));
  return sorted[i];
}

/// `cycles` paced cycles of the active scenario of `T` (harness.hpp's Timed): a new twist
/// through the controller's own hand-over before every update(), only update() timed.
template <class T>
PacedResult run_paced(T & t, int cycles, std::int64_t pace)
{
  using Clock = std::chrono::steady_clock;
  separate_cores(last_cpu());
  std::vector<double> ns(static_cast<std::size_t>(cycles));
  const auto paced = [&](int n, bool timed) {
    auto next = Clock::now();
    for (int k = 0; k < n; ++k) {
      next += std::chrono::nanoseconds(pace);
      std::this_thread::sleep_until(next);
      t.before_update();
      const auto t0 = Clock::now();
      t.update();
      const auto t1 = Clock::now();
      if (timed) {
        ns[static_cast<std::size_t>(k)] =
          static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
      }
    }
  };
  paced(std::max(50, cycles / 10), false);  // warm: caches, the threads' first wake-ups
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::size_t published_before = t.d->published();
  const std::size_t allocs_before = allocations();
  paced(cycles, true);
  const std::size_t allocs = allocations() - allocs_before;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the threads publish the last
  PacedResult r;
  r.median_ns = percentile(ns, 0.5);
  r.p90_ns = percentile(ns, 0.9);
  r.p99_ns = percentile(ns, 0.99);
  double sum = 0.0;
  for (double v : ns) sum += v;
  r.mean_ns = sum / static_cast<double>(ns.size());
  r.messages_per_cycle =
    static_cast<double>(t.d->published() - published_before) / static_cast<double>(cycles);
  r.allocs_per_cycle = static_cast<double>(allocs) / static_cast<double>(cycles);
  return r;
}
}  // namespace bench

#endif  // MULINEX_BENCH__PACED_HPP_
