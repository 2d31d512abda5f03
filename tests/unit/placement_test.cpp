// The placement rules (common/dds placement.hpp): which CPUs `--cpus auto` gives each class of
// process, the CPU lists the option takes, and a placement applied to this very process.
#include "heliflex/dds/placement.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "heliflex/dds/node.hpp"
#include "heliflex/dds/thread_kinds.hpp"
#include "heliflex/errors.hpp"

using heliflex::ConfigError;
using namespace heliflex::dds;

TEST(Placement, AutoPutsTheCriticalPathOnTheFirstCpuAndTheRestOnTheOthers) {
  EXPECT_EQ(auto_cpus({0, 1}, PlacementClass::kCriticalPath), std::vector<int>{0});
  EXPECT_EQ(auto_cpus({0, 1}, PlacementClass::kOther), std::vector<int>{1});
  EXPECT_EQ(auto_cpus({2, 3, 5, 8}, PlacementClass::kCriticalPath), std::vector<int>{2});
  EXPECT_EQ(auto_cpus({2, 3, 5, 8}, PlacementClass::kOther), (std::vector<int>{3, 5, 8}));
  // One CPU (or a process already restricted to one, e.g. by taskset): nothing to place.
  EXPECT_TRUE(auto_cpus({4}, PlacementClass::kCriticalPath).empty());
  EXPECT_TRUE(auto_cpus({4}, PlacementClass::kOther).empty());
  EXPECT_TRUE(auto_cpus({}, PlacementClass::kOther).empty());
}

TEST(Placement, CpuListsAreParsedAndBadOnesRefusedByName) {
  EXPECT_EQ(parse_cpu_list("0", "--cpus"), std::vector<int>{0});
  EXPECT_EQ(parse_cpu_list("3,1,1", "--cpus"), (std::vector<int>{1, 3}));
  EXPECT_EQ(parse_cpu_list("2-4,7", "--cpus"), (std::vector<int>{2, 3, 4, 7}));
  for (const char* bad : {"", "a", "1,", ",1", "4-2", "-1", "1-", "1024", "0x1", "1;2"}) {
    try {
      parse_cpu_list(bad, "--cpus");
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--cpus"), std::string::npos) << what;
      EXPECT_NE(what.find("0..1023"), std::string::npos) << what;
    }
  }
  EXPECT_EQ(cpu_list_text({0}), "0");
  EXPECT_EQ(cpu_list_text({0, 1}), "0,1");
  EXPECT_EQ(cpu_list_text({1, 2, 3, 6}), "1-3,6");
}

TEST(Placement, RealtimeValuesAreCheckedByName) {
  for (const char* good : {"auto", "off", "0", "1", "50", "98"})
    EXPECT_EQ(realtime_option_problem(good), "") << good;
  for (const char* bad : {"", "on", "-1", "99", "5x", "high"})
    EXPECT_NE(realtime_option_problem(bad).find("1..98"), std::string::npos) << bad;
}

TEST(Placement, TheEnvironmentTurnsTheDefaultsOff) {
  const char* old = std::getenv("HELIFLEX_PLACEMENT");
  const std::string saved = old ? old : "";
  unsetenv("HELIFLEX_PLACEMENT");
  EXPECT_EQ(placement_from_env().cpus, "auto");
  EXPECT_EQ(placement_from_env().realtime, "auto");
  setenv("HELIFLEX_PLACEMENT", "off", 1);
  EXPECT_EQ(placement_from_env().cpus, "off");
  EXPECT_EQ(placement_from_env().realtime, "off");
  if (old)
    setenv("HELIFLEX_PLACEMENT", saved.c_str(), 1);
  else
    unsetenv("HELIFLEX_PLACEMENT");
}

// Applied to this process: every thread it already has ends up on the CPUs, and a thread
// started afterwards inherits them.
TEST(Placement, AppliedToEveryThreadOfTheProcess) {
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof(before), &before), 0);
  std::vector<int> allowed;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &before)) allowed.push_back(c);
  if (allowed.size() < 2) GTEST_SKIP() << "one CPU: auto places nothing";
  bool stop = false;
  cpu_set_t earlier_thread;
  std::thread early([&] {
    while (!__atomic_load_n(&stop, __ATOMIC_ACQUIRE)) std::this_thread::yield();
    sched_getaffinity(0, sizeof(earlier_thread), &earlier_thread);
  });
  PlacementOptions o;
  o.realtime = "off";
  apply_placement(o, PlacementClass::kCriticalPath, 50);
  cpu_set_t later_thread;
  std::thread([&] { sched_getaffinity(0, sizeof(later_thread), &later_thread); }).join();
  __atomic_store_n(&stop, true, __ATOMIC_RELEASE);
  early.join();
  for (const cpu_set_t* s : {&earlier_thread, &later_thread}) {
    EXPECT_EQ(CPU_COUNT(s), 1);
    EXPECT_TRUE(CPU_ISSET(allowed.front(), s));
  }
  // A CPU this process may not use is refused by name.
  o.cpus = std::to_string(allowed.back() + 1);
  EXPECT_THROW(apply_placement(o, PlacementClass::kOther, 0), ConfigError);
  sched_setaffinity(0, sizeof(before), &before);
}

namespace {
// A thread's scheduling policy and real-time priority from /proc (fields 41 and 40 of its stat).
std::pair<int, int> policy_and_priority(int tid) {
  std::ifstream f("/proc/self/task/" + std::to_string(tid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::istringstream rest(text.substr(text.rfind(')') + 2));  // from field 3 on
  std::vector<std::string> fields((std::istream_iterator<std::string>(rest)),
                                  std::istream_iterator<std::string>());
  return {std::stoi(fields.at(41 - 3)), std::stoi(fields.at(40 - 3))};
}
}  // namespace

// A Fast DDS participant's flow-controller threads are told apart from its others (the
// interposed pthread_create, thread_kinds.hpp), and real time puts them one SCHED_FIFO priority
// below every other thread (as root; else only the first half).
TEST(Placement, RealtimePutsTheBusyWaitingFastDdsThreadsOnePriorityLower) {
  DdsOptions o;
  o.domain_id = 138;
  Node node(o, "placement-test");
  EXPECT_TRUE(thread_kinds_known());
  const std::vector<int> busy = busy_waiting_threads();
  ASSERT_FALSE(busy.empty()) << "no FlowControllerImpl thread seen";
  EXPECT_LE(busy.size(), 4u);  // Fast DDS 2.9.1: its sync and async flow controllers
  if (geteuid() != 0) GTEST_SKIP() << "SCHED_FIFO needs root";
  ASSERT_TRUE(set_realtime_all_threads(5, "test"));
  int fifo = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
    const int tid = std::stoi(e.path().filename().string());
    const auto [policy, priority] = policy_and_priority(tid);
    EXPECT_EQ(policy, SCHED_FIFO) << tid;
    if (std::find(busy.begin(), busy.end(), tid) != busy.end()) {
      EXPECT_EQ(priority, 4) << tid;
    } else {
      EXPECT_EQ(priority, 5) << tid;
      ++fifo;
    }
  }
  EXPECT_GE(fifo, 3);  // this thread and Fast DDS's receiving and event threads
  // A thread started now inherits SCHED_FIFO; a new participant's flow controller goes lower.
  DdsOptions o2;
  o2.domain_id = 138;
  Node second(o2, "placement-test-2");
  const std::vector<int> busy2 = busy_waiting_threads();
  ASSERT_GT(busy2.size(), busy.size());
  for (int tid : busy2) EXPECT_EQ(policy_and_priority(tid), std::make_pair(SCHED_FIFO, 4)) << tid;
  int later = -1;
  std::thread([&] { later = sched_getscheduler(0); }).join();
  EXPECT_EQ(later, SCHED_FIFO);
  // Back to normal for the rest of the tests.
  const sched_param normal{};
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) {
    const int tid = std::stoi(e.path().filename().string());
    sched_setscheduler(tid, SCHED_OTHER, &normal);
  }
  munlockall();
}
