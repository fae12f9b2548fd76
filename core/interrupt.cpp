#include "core/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace toponav {
namespace {

std::atomic<int> g_signals{0};     // lock-free: safe to touch in a signal handler
std::atomic<bool> g_graceful{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int) {
  // a command that never looks at the flag ends at once; the second signal always does
  if (!g_graceful.load() || g_signals.fetch_add(1) > 0) _exit(130);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void stop_gracefully_on_signal() { g_graceful = true; }

bool interrupted() { return g_signals.load() > 0; }

void throw_if_interrupted(const std::string& what) {
  if (interrupted()) throw Interrupted(what);
}

}  // namespace toponav
