#include "heliflex/dds/placement.hpp"

#include <dirent.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "heliflex/dds/thread_kinds.hpp"
#include "heliflex/errors.hpp"

namespace heliflex::dds {

namespace {

constexpr int kMaxCpu = 1023;  // CPU_SETSIZE

std::vector<int> thread_ids() {
  std::vector<int> tids;
  if (DIR* d = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(d))
      if (e->d_name[0] != '.') tids.push_back(std::atoi(e->d_name));
    closedir(d);
  }
  if (tids.empty()) tids.push_back(static_cast<int>(syscall(SYS_gettid)));
  return tids;
}

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

// -1 for auto, 0 for off, else the priority.
int realtime_priority(const std::string& text, int default_priority) {
  if (text == "auto") return default_priority > 0 ? -1 : 0;
  if (text == "off") return 0;
  return std::atoi(text.c_str());
}

}  // namespace

std::string realtime_option_problem(const std::string& text) {
  if (text == "auto" || text == "off") return "";
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < 0 || v > 98)
    return "'" + text + "' is not allowed: auto, off, or a SCHED_FIFO priority 1..98 (0 = off)";
  return "";
}

PlacementOptions placement_from_env() {
  PlacementOptions o;
  if (const char* p = std::getenv("HELIFLEX_PLACEMENT"); p && std::string(p) == "off") {
    o.cpus = "off";
    o.realtime = "off";
  }
  return o;
}

std::vector<int> auto_cpus(const std::vector<int>& allowed, PlacementClass cls) {
  if (allowed.size() < 2) return {};
  if (cls == PlacementClass::kCriticalPath) return {allowed.front()};
  return {allowed.begin() + 1, allowed.end()};
}

std::vector<int> parse_cpu_list(const std::string& text, const std::string& option) {
  const auto bad = [&] {
    return ConfigError("(command line)", option,
                       "'" + text + "' is not allowed: auto, off, or a list of CPUs 0.." +
                           std::to_string(kMaxCpu) + " such as 0 or 1,3 or 2-5");
  };
  std::vector<int> cpus;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const std::size_t dash = item.find('-');
    const auto number = [&](const std::string& s) {
      char* end = nullptr;
      const long v = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || *end != '\0' || v < 0 || v > kMaxCpu) throw bad();
      return static_cast<int>(v);
    };
    const int lo = number(item.substr(0, dash));
    const int hi = dash == std::string::npos ? lo : number(item.substr(dash + 1));
    if (hi < lo) throw bad();
    for (int c = lo; c <= hi; ++c) cpus.push_back(c);
    at = comma + 1;
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

std::string cpu_list_text(const std::vector<int>& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(cpus[i]);
    if (j > i) out += (j == i + 1 ? "," : "-") + std::to_string(cpus[j]);
    i = j + 1;
  }
  return out;
}

void apply_placement(const PlacementOptions& o, PlacementClass cls, int default_priority) {
  if (o.cpus != "off") {
    const std::vector<int> allowed = allowed_cpus();
    const bool automatic = o.cpus == "auto";
    const std::vector<int> cpus =
        automatic ? auto_cpus(allowed, cls) : parse_cpu_list(o.cpus, "--cpus");
    if (!automatic)
      for (int c : cpus)
        if (std::find(allowed.begin(), allowed.end(), c) == allowed.end())
          throw ConfigError("(command line)", "--cpus",
                            "CPU " + std::to_string(c) + " is not one this process may use (" +
                                cpu_list_text(allowed) + ")");
    if (!cpus.empty()) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (int c : cpus) CPU_SET(c, &set);
      bool ok = true;
      for (int tid : thread_ids()) ok = sched_setaffinity(tid, sizeof(set), &set) == 0 && ok;
      if (!ok)
        spdlog::warn("placement: CPUs {} refused ({}); going on where the system puts it",
                     cpu_list_text(cpus), std::strerror(errno));
      else if (automatic)
        spdlog::info("placement: on CPU {} ({}; --cpus off to turn off)", cpu_list_text(cpus),
                     cls == PlacementClass::kCriticalPath
                         ? "the step's critical path, the rest on " +
                               cpu_list_text(auto_cpus(allowed, PlacementClass::kOther))
                         : "the critical path on " +
                               cpu_list_text(auto_cpus(allowed, PlacementClass::kCriticalPath)));
      else
        spdlog::info("placement: on CPU {} (--cpus)", cpu_list_text(cpus));
    }
  }
  const int prio = realtime_priority(o.realtime, default_priority);
  if (prio > 0) set_realtime_all_threads(prio, "--realtime " + o.realtime);
}

void apply_realtime_for_run(const PlacementOptions& o, bool paced, int default_priority) {
  if (paced && realtime_priority(o.realtime, default_priority) == -1)
    set_realtime_all_threads(default_priority, "a paced run, --realtime auto");
}

bool set_realtime_all_threads(int priority, const std::string& why) {
  // Every thread on SCHED_FIFO `priority` but Fast DDS's flow-controller threads, which
  // busy-wait and go one priority lower (thread_kinds.hpp says why and how they are known).
  // Threads started later inherit SCHED_FIFO; a flow-controller thread puts itself lower.
  const bool known = thread_kinds_known();
  const std::vector<int> busy = busy_waiting_threads();
  const int self = static_cast<int>(syscall(SYS_gettid));
  sched_param sp{};
  sp.sched_priority = priority;
  const sched_param normal{};
  int err = 0, lower = 0;
  for (int tid : thread_ids()) {
    int rc = 0;
    if (!known) {
      // Not told apart: only this thread on SCHED_FIFO (slower, but nothing can spin at FIFO).
      rc = tid == self ? sched_setscheduler(tid, SCHED_FIFO, &sp)
                       : sched_setscheduler(tid, SCHED_OTHER, &normal);
    } else if (std::find(busy.begin(), busy.end(), tid) != busy.end()) {
      rc = set_busy_waiter_scheduling(tid, priority) ? 0 : -1;
      ++lower;
    } else {
      rc = sched_setscheduler(tid, SCHED_FIFO, &sp);
    }
    if (rc != 0 && err == 0) err = errno;
  }
  if (err != 0) {
    spdlog::warn(
        "real time: SCHED_FIFO {} for {} refused ({}): going on at normal priority, steps may "
        "be late under load (root or CAP_SYS_NICE allows it; --realtime off silences this)",
        priority, why, std::strerror(err));
    return false;
  }
  if (!known)
    spdlog::warn(
        "real time: Fast DDS's flow-controller threads not told apart (thread_kinds.hpp): only "
        "the step loop's thread on SCHED_FIFO");
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    spdlog::warn("real time: mlockall refused ({}); going on with SCHED_FIFO {} unlocked",
                 std::strerror(errno), priority);
  else
    spdlog::info(
        "real time: SCHED_FIFO {} and memory locked ({}); Fast DDS's busy-waiting threads ({}) "
        "at {}",
        priority, why, lower, priority - 1);
  return true;
}

}  // namespace heliflex::dds
