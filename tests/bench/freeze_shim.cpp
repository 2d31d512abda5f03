// LD_PRELOAD shim for tests/bench/frozen_peer.sh: after SIGUSR2, the next time this process
// takes a process-shared mutex with pthread_mutex_timedlock (Fast DDS 2.9.1's shared-memory
// port and segment locks; glibc marks such a mutex with bit 128 of __kind), it stops itself
// (SIGSTOP) while holding it: a process that hangs at the worst moment, on purpose. A process
// without such a mutex (the loopback UDP transport) never stops.
#include <dlfcn.h>
#include <pthread.h>

#include <csignal>

namespace {
volatile std::sig_atomic_t armed = 0;
void on_usr2(int) {
  armed = 1;
}
__attribute__((constructor)) void install() {
  std::signal(SIGUSR2, on_usr2);
}
}  // namespace

extern "C" int pthread_mutex_timedlock(pthread_mutex_t* m, const struct timespec* t) {
  using Fn = int (*)(pthread_mutex_t*, const struct timespec*);
  static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "pthread_mutex_timedlock"));
  const int r = real(m, t);
  if (r == 0 && armed && (m->__data.__kind & 128) != 0) {
    armed = 0;
    std::raise(SIGSTOP);
  }
  return r;
}
