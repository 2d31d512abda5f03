#pragma once
// Tells Fast DDS's busy-waiting threads from its others, so that set_realtime_all_threads
// (placement.hpp) can leave them off SCHED_FIFO.
//
// Fast DDS 2.9.1's flow-controller thread (FlowControllerImpl::run) busy-waits on a writer's
// lock: try_lock, and on failure round again (ros2/rmw_fastrtps#666). On SCHED_FIFO, pinned to
// one CPU with the thread holding the lock at the same priority, it never let that thread run
// again (measured 2026-12-22: a live run's controls at 95 % of its CPU for 18 min, the
// supervisor beside it starved). Its receiving threads, which deliver (and for the rotor and
// the airframe compute) each step, must stay on SCHED_FIFO: at nice -20 instead, a paced main
// job was late in 0.42-0.47 % of its steps quiet and 0.54-0.86 % beside a busy loop, against
// 0.097 % and 0.027 % (tests/bench/run_bench.sh realtime, 60 s, 2026-12-22).
//
// How: heliflex_dds defines pthread_create (thread_kinds.cpp), which calls the C library's and
// records each thread that runs a FlowControllerImpl, by the type of its std::thread state. Such
// a thread started by a SCHED_FIFO thread takes itself off SCHED_FIFO as it starts.
#include <vector>

namespace heliflex::dds {

// The nice value of the threads kept off SCHED_FIFO.
inline constexpr int kMiddlewareNice = -20;

// Thread ids of this process's live Fast DDS flow-controller threads.
std::vector<int> busy_waiting_threads();

// False if the interposed pthread_create could not learn std::thread's start routine (then
// busy_waiting_threads() is empty and means nothing) or ran out of slots.
bool thread_kinds_known();

}  // namespace heliflex::dds
