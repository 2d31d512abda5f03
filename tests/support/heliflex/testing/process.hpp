// Starting real processes with a deadline on every wait, so that none survives a test (the
// destructor kills whatever is still running). Part of heliflex_testing (heliflex::testing).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "heliflex/shm_files.hpp"

extern char** environ;

namespace heliflex::testing {

class Process {
 public:
  // cwd: the child's working folder ("" = this one's).
  Process(const std::string& exe, const std::vector<std::string>& args, const std::string& log,
          const std::string& cwd = "") {
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
    if (posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) {
      posix_spawn_file_actions_destroy(&fa);
      throw std::runtime_error("cannot start " + exe);
    }
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Process() {
    if (!exit_code_) {
      ::kill(pid_, SIGCONT);
      ::kill(pid_, SIGTERM);
      if (!wait_for(3.0)) {
        ::kill(pid_, SIGKILL);
        wait_for(3.0);
      }
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) { ::kill(pid_, sig); }

  // Waits at most timeout_s for the exit; returns true if it exited.
  bool wait_for(double timeout_s) {
    if (exit_code_) return true;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        exit_code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return true;
      }
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::optional<int> exit_code() const { return exit_code_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// Processes killed by a test or a benchmark leave their shared-memory segments, port rings
// and semaphores in /dev/shm. Call once the domain's processes are gone: what no live process
// uses is removed (heliflex::remove_stale_shm_files, safe beside tests running in
// parallel), and the port files of the domain (ports 7400 + 250 domain .. + 249), which
// belong to whoever uses that domain alone.
inline void remove_stale_shm(int domain) {
  heliflex::remove_stale_shm_files("/dev/shm", 0.0);
  if (domain < 0) return;
  for (int port = 7400 + 250 * domain; port < 7400 + 250 * (domain + 1); ++port) {
    const std::string p = "fastrtps_port" + std::to_string(port);
    ::unlink(("/dev/shm/" + p).c_str());
    ::unlink(("/dev/shm/sem." + p + "_mutex").c_str());
  }
}

}  // namespace heliflex::testing
