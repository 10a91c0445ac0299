#pragma once
// SIGINT/SIGTERM (drain and stop) and SIGHUP (reload) for the daemon, taken on one thread with
// sigwait, so a signal never interrupts a stage. Construct it before any other thread starts:
// every thread created afterwards inherits the blocked mask.

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <thread>

#include "runtime/stop_signal.h"

namespace aotrack::app {

class SignalWatcher {
 public:
  SignalWatcher() {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGUSR1}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    // A reader that closes the tracks pipe is an output error (EPIPE, counted and reported),
    // not a reason for the kernel to kill the daemon before it can say so.
    ::signal(SIGPIPE, SIG_IGN);
    thread_ = std::thread([this] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set_, &sig) != 0) continue;
        if (sig == SIGUSR1) return;  // our own wake-up at exit
        if (sig == SIGHUP) {
          reload_.store(true);
        } else {
          stop_.request();
        }
      }
    });
  }
  ~SignalWatcher() {
    pthread_kill(thread_.native_handle(), SIGUSR1);
    thread_.join();
  }
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

  bool stop_requested() const { return stop_.requested(); }
  // Wakes waits (the replay pacer's) the moment SIGINT/SIGTERM arrives.
  const runtime::StopSignal& stop_signal() const { return stop_; }
  bool take_reload() { return reload_.exchange(false); }

 private:
  sigset_t set_{};
  std::thread thread_;
  runtime::StopSignal stop_;
  std::atomic<bool> reload_{false};
};

}  // namespace aotrack::app
