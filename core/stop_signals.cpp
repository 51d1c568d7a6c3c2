#include "core/stop_signals.hpp"

#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <thread>

#include "core/io/output_dir.hpp"

namespace sbrm {

namespace {

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};
std::atomic<void (*)(int)> g_hook{nullptr};

sigset_t stop_set() {
  sigset_t s;
  sigemptyset(&s);
  for (int sig : kStopSignals) sigaddset(&s, sig);
  return s;
}

[[noreturn]] void end_by(int sig) {
  remove_live_staging();
  std::fprintf(stderr, "sbrm: stopped by SIG%s; the run's unfinished files were removed\n",
               ::sigabbrev_np(sig));
  std::fflush(stderr);
  ::signal(sig, SIG_DFL);
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &s, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);
}

void wait_for_stop() {
  const sigset_t s = stop_set();
  bool hooked = false;
  for (;;) {
    int sig = 0;
    if (::sigwait(&s, &sig) != 0) continue;
    void (*hook)(int) = g_hook.load();
    if (hook && !hooked) {
      hooked = true;
      hook(sig);
      continue;
    }
    end_by(sig);
  }
}

}  // namespace

void install_stop_signals() {
  ::signal(SIGXFSZ, SIG_IGN);
  const sigset_t s = stop_set();
  ::pthread_sigmask(SIG_BLOCK, &s, nullptr);
  std::thread(wait_for_stop).detach();
}

void set_stop_hook(void (*hook)(int)) { g_hook.store(hook); }

bool reset_stop_signals_in_child(int parent_pid) noexcept {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent_pid) return false;
  for (int sig : kStopSignals) ::signal(sig, SIG_DFL);
  const sigset_t s = stop_set();
  ::pthread_sigmask(SIG_UNBLOCK, &s, nullptr);
  return true;
}

}  // namespace sbrm
