// Test support: start real processes with a deadline on every wait, and make sure none
// survives the test (the destructor kills whatever is still running).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace heliflex::test {

class Process {
 public:
  Process(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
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

// Processes killed by a test or a benchmark leave their shared-memory segments and port files
// in /dev/shm. Fast DDS's own tool removes the stale segments (those no live process holds a
// lock on: safe beside tests running in parallel), not the port files; those of a domain
// (ports 7400 + 250 domain .. + 249) belong to whoever uses that domain alone. Call once the
// domain's processes are gone. Without the tool only the port files are removed.
// Fast DDS data-sharing segments (/dev/shm/fast_datasharing_*) that no live process maps: what
// killed processes left (the segments of other runs going on are mapped, so they stay).
inline std::vector<std::string> unmapped_datasharing_segments() {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fast_datasharing_", 0) == 0) found.push_back(e.path().string());
  }
  if (found.empty()) return found;
  std::string maps;
  for (const auto& p : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = p.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(p.path() / "maps");
    std::string line;
    while (std::getline(in, line))
      if (line.find("/dev/shm/fast_datasharing_") != std::string::npos) maps += line + "\n";
  }
  std::vector<std::string> unmapped;
  for (const auto& f : found)
    if (maps.find(f) == std::string::npos) unmapped.push_back(f);
  return unmapped;
}

inline void remove_stale_shm(int domain) {
  for (const auto& f : unmapped_datasharing_segments()) ::unlink(f.c_str());
  if (std::system("command -v fastdds >/dev/null 2>&1") == 0) {
    [[maybe_unused]] const int rc = std::system("fastdds shm clean >/dev/null 2>&1");
  }
  if (domain < 0) return;
  for (int port = 7400 + 250 * domain; port < 7400 + 250 * (domain + 1); ++port) {
    const std::string p = "fastrtps_port" + std::to_string(port);
    ::unlink(("/dev/shm/" + p).c_str());
    ::unlink(("/dev/shm/sem." + p + "_mutex").c_str());
  }
}

}  // namespace heliflex::test
