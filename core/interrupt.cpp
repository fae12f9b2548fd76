#include "core/interrupt.h"

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>

namespace toponav {
namespace {

std::atomic<int> g_signals{0};     // lock-free: safe to touch in a signal handler
std::atomic<bool> g_graceful{false};
std::atomic<const char*> g_kept{"nothing written"};  // what an immediate exit says it leaves
static_assert(std::atomic<const char*>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

/// The temp paths to remove on an immediate exit: slots the handler reads without a lock (a
/// slot's path is written before its state turns to kReady).
constexpr int kFree = 0, kReady = 2, kLock = 3;  // kLock: an output's lock file, unlinked by the handler itself
struct TempSlot {
  std::atomic<int> state{kFree};
  char path[4096];
};
TempSlot g_temps[256];
std::mutex g_temps_mutex;  // registering and forgetting (never taken in the handler)

/// In the handler: `rm -rf -- PATH…` of every registered path, run by a child once this process
/// has exited — its other threads may still be writing into those folders until then. _Fork
/// (unlike fork, which takes malloc's locks and runs atfork handlers), open, dup2, getppid,
/// nanosleep and execve are async-signal-safe; the child runs nothing else, with standard input
/// and output on /dev/null so that `out=$(toponav …)` does not wait for it. Best effort: a
/// scheduler that kills the whole process group at once (Slurm, systemd) may kill the child too.
/// Whether `path` (a slot's bytes, as the child sees them) names a toponav temp: an absolute path
/// whose last part is hidden and holds ".tmp" — so a slot torn by a concurrent reuse never hands
/// `rm` anything else (plain loops: the string functions are not all async-signal-safe).
bool looks_like_temp(const char* path) {
  if (path[0] != '/') return false;
  const char* name = path;
  for (const char* c = path; *c; ++c)
    if (*c == '/') name = c + 1;
  if (name[0] != '.') return false;
  for (const char* c = name; c[0] && c[1] && c[2] && c[3]; ++c)
    if (c[0] == '.' && c[1] == 't' && c[2] == 'm' && c[3] == 'p') return true;
  return false;
}

void remove_registered_temps() {
  const pid_t parent = getpid();
  if (_Fork() != 0) return;
  // the child: its copy of the slots is the parent's at the moment of the fork
  const char* argv[sizeof g_temps / sizeof g_temps[0] + 4];
  int n = 0;
  argv[n++] = "rm", argv[n++] = "-rf", argv[n++] = "--";
  for (TempSlot& s : g_temps) {
    s.path[sizeof s.path - 1] = '\0';
    if (s.state.load() == kReady && looks_like_temp(s.path)) argv[n++] = s.path;
  }
  if (n == 3) _exit(0);
  argv[n] = nullptr;
  const int null = open("/dev/null", O_RDWR);
  if (null >= 0) dup2(null, 0), dup2(null, 1), dup2(null, 2);
  while (getppid() == parent) {
    const timespec pause{0, 2'000'000};
    nanosleep(&pause, nullptr);
  }
  char* const envp[] = {nullptr};
  execve("/bin/rm", const_cast<char* const*>(argv), envp);
  _exit(127);
}

extern "C" void on_signal(int) {
  // a command that never looks at the flag ends at once; the second signal always does
  if (!g_graceful.load() || g_signals.fetch_add(1) > 0) {
    // lock files first, while this process still holds their locks: a run that locks one after we
    // are gone must never lose it to a cleanup of ours
    for (TempSlot& s : g_temps)
      if (s.state.load() == kLock) unlink(s.path);
    remove_registered_temps();
    static const char msg[] = "toponav: interrupted (SIGINT or SIGTERM): stopped at once, ";
    const char* kept = g_kept.load();
    [[maybe_unused]] ssize_t w = write(2, msg, sizeof msg - 1);
    w = write(2, kept, strlen(kept));  // strlen and write are async-signal-safe
    w = write(2, "\n", 1);
    _exit(130);
  }
}

std::string absolute_text(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::absolute(p, ec);
  return (ec ? p : a).lexically_normal().string();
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

InterruptNote::InterruptNote(const char* kept) : previous_(g_kept.exchange(kept)) {}
InterruptNote::~InterruptNote() { g_kept.store(previous_); }

bool interrupted() { return g_signals.load() > 0; }

void throw_if_interrupted(const std::string& what) {
  if (interrupted()) throw Interrupted(what);
}

namespace {
void register_path(const std::filesystem::path& path, int state) {
  const std::string p = absolute_text(path);
  if (p.size() >= sizeof(TempSlot::path)) return;
  const std::lock_guard<std::mutex> lock(g_temps_mutex);
  for (TempSlot& s : g_temps)
    if (s.state.load() == kFree) {
      std::memcpy(s.path, p.c_str(), p.size() + 1);
      s.state.store(state);
      return;
    }
}
}  // namespace

void register_temp_path(const std::filesystem::path& path) { register_path(path, kReady); }
void register_lock_path(const std::filesystem::path& path) { register_path(path, kLock); }

void forget_temp_path(const std::filesystem::path& path) {
  const std::string p = absolute_text(path);
  const std::lock_guard<std::mutex> lock(g_temps_mutex);
  for (TempSlot& s : g_temps)
    if ((s.state.load() == kReady || s.state.load() == kLock) && p == s.path) s.state.store(kFree);
}

}  // namespace toponav
