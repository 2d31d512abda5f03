// The machine's floor for a round trip between two processes: a one-byte ping-pong through two
// pipes (the parent times it), for the benchmarks that compare against it.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <vector>

namespace heliflex::test {

struct PipeFloor {
  std::vector<double> rtt_us;  // `n` round trips after the warm-up (fewer if a pipe failed)
  double wall_s = 0;           // of the whole ping-pong, warm-up included
};

inline PipeFloor pipe_floor_round_trips(int n, int warm_up = 2000) {
  PipeFloor out;
  int a[2], b[2];
  if (pipe(a) != 0) return out;
  if (pipe(b) != 0) {
    close(a[0]);
    close(a[1]);
    return out;
  }
  const pid_t child = fork();
  if (child == 0) {
    close(a[1]);  // else the child's own write end keeps its read from seeing the end
    close(b[0]);
    char c;
    while (read(a[0], &c, 1) == 1)
      if (write(b[1], &c, 1) != 1) break;
    _exit(0);
  }
  close(a[0]);
  close(b[1]);
  out.rtt_us.reserve(static_cast<std::size_t>(n));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n + warm_up; ++i) {
    char c = 'x';
    const auto s = std::chrono::steady_clock::now();
    if (write(a[1], &c, 1) != 1 || read(b[0], &c, 1) != 1) break;
    if (i >= warm_up)
      out.rtt_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - s).count());
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  close(a[1]);
  close(b[0]);
  waitpid(child, nullptr, 0);
  return out;
}

}  // namespace heliflex::test
