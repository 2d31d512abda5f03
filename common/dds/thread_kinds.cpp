// Which of this process's threads are Fast DDS flow-controller threads (thread_kinds.hpp).
//
// Fast DDS 2.9.1 starts every thread it has with std::thread. libstdc++ hands pthread_create
// its own start routine and a std::thread::_State_impl<...> object, whose type (the symbol of
// its vtable, which libfastrtps exports) names the member function the thread runs, e.g.
// FlowControllerImpl<FlowControllerSyncPublishMode, ...>::run. This file defines
// pthread_create: it calls the C library's and, for a thread whose std::thread state names a
// FlowControllerImpl, starts it through a trampoline that records its thread id and, if it
// inherited SCHED_FIFO (a thread started by a SCHED_FIFO thread does), puts it one priority lower.
#include "heliflex/dds/thread_kinds.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace heliflex::dds {
namespace {

using CreateFn = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);

CreateFn real_create() {
  static const CreateFn f = [] {
    auto* next = reinterpret_cast<CreateFn>(dlsym(RTLD_NEXT, "pthread_create"));
    if (!next) {
      std::fprintf(stderr, "heliflex_dds: the C library's pthread_create not found (%s)\n",
                   dlerror());
      std::abort();
    }
    return next;
  }();
  return f;
}

// libstdc++'s start routine for std::thread, learnt by starting one std::thread (probe below).
std::atomic<void* (*)(void*)> g_std_thread_routine{nullptr};
std::atomic<bool> g_probing{false};

// Thread ids of the flow-controller threads alive (0 = free slot).
constexpr std::size_t kSlots = 64;
std::array<std::atomic<int>, kSlots> g_busy{};
std::atomic<bool> g_overflow{false};

// On the creating thread's stack: it waits until the new thread has registered itself, so that
// busy_waiting_threads() lists a flow-controller thread as soon as its participant exists.
struct Start {
  void* (*fn)(void*);
  void* arg;
  std::atomic<int> registered{0};
};

void* busy_waiter_trampoline(void* p) {
  auto* start = static_cast<Start*>(p);
  void* (*const fn)(void*) = start->fn;
  void* const arg = start->arg;
  const int tid = static_cast<int>(syscall(SYS_gettid));
  std::atomic<int>* slot = nullptr;
  for (auto& a : g_busy) {
    int expected = 0;
    if (a.compare_exchange_strong(expected, tid)) {
      slot = &a;
      break;
    }
  }
  if (!slot) g_overflow = true;
  // Started by a SCHED_FIFO thread: one priority below it (set_busy_waiter_scheduling).
  if (sched_getscheduler(0) == SCHED_FIFO) {
    sched_param sp{};
    sched_getparam(0, &sp);
    set_busy_waiter_scheduling(0, sp.sched_priority);
  }
  start->registered.store(1);
  start->registered.notify_one();  // `start` is not touched after this
  void* r = fn(arg);
  if (slot) slot->store(0);
  return r;
}

// True if `arg` of a std::thread start is a _State_impl whose type names a flow controller.
bool runs_flow_controller(void* arg) {
  if (!arg) return false;
  void* vptr = *static_cast<void**>(arg);  // a std::thread::_State is polymorphic
  Dl_info info{};
  if (dladdr(vptr, &info) == 0 || !info.dli_sname) return false;
  return std::strstr(info.dli_sname, "FlowControllerImpl") != nullptr;
}

// Learns libstdc++'s std::thread start routine before main (no thread of Fast DDS exists yet).
const bool g_probed = [] {
  g_probing = true;
  std::thread([] {}).join();
  g_probing = false;
  return true;
}();

}  // namespace

bool set_busy_waiter_scheduling(int tid, int priority) {
  if (priority > 1) {
    sched_param sp{};
    sp.sched_priority = priority - 1;
    return sched_setscheduler(tid, SCHED_FIFO, &sp) == 0;
  }
  const sched_param normal{};
  return sched_setscheduler(tid, SCHED_OTHER, &normal) == 0;
}

std::vector<int> busy_waiting_threads() {
  std::vector<int> tids;
  for (const auto& a : g_busy)
    if (const int t = a.load()) tids.push_back(t);
  return tids;
}

bool thread_kinds_known() {
  return g_probed && g_std_thread_routine.load() && !g_overflow;
}

}  // namespace heliflex::dds

extern "C" int pthread_create(pthread_t* thread, const pthread_attr_t* attr, void* (*start)(void*),
                              void* arg) {
  using namespace heliflex::dds;
  const CreateFn create = real_create();
  if (g_probing.load()) g_std_thread_routine = start;
  if (start == g_std_thread_routine.load() && runs_flow_controller(arg)) {
    Start s{start, arg};
    const int rc = create(thread, attr, busy_waiter_trampoline, &s);
    if (rc == 0) s.registered.wait(0);
    return rc;
  }
  return create(thread, attr, start, arg);
}
