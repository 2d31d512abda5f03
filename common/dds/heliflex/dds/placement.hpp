// Where and how a heliflex process runs on its host: its CPUs and its scheduling priority
// (deploy/README.md "Placement and priority"). Every DDS program places itself at start-up, so
// that services started by hand, by deploy/run.sh or on another host get the same placement
// from their own host's CPUs.
//
// Defaults (measured on a 2-CPU host, deploy/README.md):
// - --cpus auto: with two or more CPUs allowed to the process, the step's critical path (rotor,
//   airframe) runs on the first allowed CPU and everything else (controls, supervisor, monitor,
//   observers, stick) on the others, so that the lockstep's hand-overs wake no other CPU and the
//   rest never preempts it. With one CPU nothing is placed.
// - --realtime auto: SCHED_FIFO and memory locked for a paced run (run.pacing real_time or
//   factor), where it keeps steps on time; normal priority as fast as possible, where it measured
//   slower. Refused (not root, no CAP_SYS_NICE): one warning line, the run goes on.
// HELIFLEX_PLACEMENT=off in the environment makes both defaults off (shared machines, the tests).
#pragma once

#include <string>
#include <vector>

namespace heliflex::dds {

enum class PlacementClass {
  kCriticalPath,  // rotor, airframe: every step waits on them in turn
  kOther,         // controls, supervisor, monitor, observers, stick
};

struct PlacementOptions {
  std::string cpus = "auto";      // auto | off | a CPU list ("0", "2-3,6")
  std::string realtime = "auto";  // auto | off | a SCHED_FIFO priority 1..98 (0 = off)
};

// The defaults above, or "off" for both with HELIFLEX_PLACEMENT=off.
PlacementOptions placement_from_env();

// Pure: the CPUs `auto` gives a process of class `cls` among `allowed` (sorted, distinct):
// empty (nothing to place) with fewer than two.
std::vector<int> auto_cpus(const std::vector<int>& allowed, PlacementClass cls);
// "0", "1,3", "2-5,7" -> the CPUs, sorted and distinct; otherwise ConfigError naming `option`
// and the allowed form (0..1023).
std::vector<int> parse_cpu_list(const std::string& text, const std::string& option);
// "0,2-3" for {0, 2, 3}.
std::string cpu_list_text(const std::vector<int>& cpus);
// "" if `text` is a --realtime value (auto, off, 0..98), else what is wrong with it.
std::string realtime_option_problem(const std::string& text);

// Puts this process (every thread it has so far; later threads inherit) on its CPUs, and with
// an explicit --realtime PRIO on SCHED_FIFO PRIO (set_realtime_all_threads), before its DDS
// participant exists. Logs one
// line of what it did. ConfigError for a CPU list this process may not use.
void apply_placement(const PlacementOptions& o, PlacementClass cls, int default_priority);

// Once the run is known: with --realtime auto and a paced run, set_realtime_all_threads.
void apply_realtime_for_run(const PlacementOptions& o, bool paced, int default_priority);

// SCHED_FIFO `priority` on every thread of this process but Fast DDS's busy-waiting
// flow-controller threads (SCHED_FIFO priority - 1; thread_kinds.hpp), and mlockall; false (a
// warning logged, naming `why`) if the kernel refused SCHED_FIFO.
bool set_realtime_all_threads(int priority, const std::string& why);

}  // namespace heliflex::dds
