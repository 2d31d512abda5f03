#pragma once
// Tells Fast DDS's busy-waiting threads from its others, so that set_realtime_all_threads
// (placement.hpp) can leave them off SCHED_FIFO.
//
// Fast DDS 2.9.1's flow-controller thread (FlowControllerImpl::run) busy-waits on a writer's
// lock: try_lock, and on failure round again (ros2/rmw_fastrtps#666). On SCHED_FIFO, pinned to
// one CPU with the thread holding the lock at the same priority, it never let that thread run
// again (measured 2026-12-22: a live run's controls at 95 % of its CPU for 18 min, the
// supervisor beside it starved). One priority below the process's other threads, any holder
// preempts it as soon as it can run, so it spins at most while the holder is blocked.
// Tried and measured: every Fast DDS thread at SCHED_OTHER nice -20 (only the step loop on
// FIFO) made a paced main job late in 0.42-0.47 % of its steps quiet and 0.54-0.86 % beside a
// busy loop, against 0.097 % and 0.027 %: the receiving threads deliver (and for the rotor and
// the airframe compute) each step; and the flow-controller threads alone at SCHED_OTHER nice
// -20 (the rest FIFO): 0.09-0.45 % quiet in 6 runs against 0.02-0.15 % for all-FIFO
// interleaved (tests/bench/run_bench.sh realtime, 60 s, 2026-12-22), where a FIFO thread that
// needs the lock the preempted flow-controller holds waits behind everything else.
//
// How: heliflex_dds defines pthread_create (thread_kinds.cpp), which calls the C library's and
// records each thread that runs a FlowControllerImpl, by the type of its std::thread state. Such
// a thread started by a SCHED_FIFO thread puts itself one priority lower as it starts.
#include <vector>

namespace heliflex::dds {

// A busy-waiting thread's scheduling when the process's others are on SCHED_FIFO `priority`:
// SCHED_FIFO priority - 1 (SCHED_OTHER at priority 1). tid 0 = the calling thread.
bool set_busy_waiter_scheduling(int tid, int priority);

// Thread ids of this process's live Fast DDS flow-controller threads.
std::vector<int> busy_waiting_threads();

// False if the interposed pthread_create could not learn std::thread's start routine (then
// busy_waiting_threads() is empty and means nothing) or ran out of slots.
bool thread_kinds_known();

}  // namespace heliflex::dds
