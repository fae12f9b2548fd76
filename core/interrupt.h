#pragma once
/// @file
/// @brief Ctrl-C and SIGTERM for long commands (eval, render): the first signal asks them to stop
/// at the next safe point — between episodes, between frames — and unwind, so no file is left
/// half-written and staging folders are removed by their destructors; a second signal exits at
/// once (exit status 130).
#include <filesystem>
#include <string>

#include "core/error.h"

namespace toponav {

/// @brief The error a command throws when it stops on a signal (the CLI exits with 130).
class Interrupted : public Error {
 public:
  explicit Interrupted(const std::string& what) : Error(what, "interrupted (SIGINT or SIGTERM): nothing written") {}
  /// @brief A stop that kept something: `kept` says what (eval keeps its finished entries).
  Interrupted(const std::string& what, const std::string& kept)
      : Error(what, "interrupted (SIGINT or SIGTERM): " + kept) {}
};

/// @brief Installs the handlers for SIGINT and SIGTERM (once, at program start). Until a command
/// declares itself stoppable, a signal ends the process at once, as without the handlers.
void install_interrupt_handlers();
/// @brief Declares that the running command checks interrupted() at safe points (eval, render):
/// from now on the first signal only sets the flag.
void stop_gracefully_on_signal();
/// @brief Whether a signal came since the handlers were installed.
bool interrupted();
/// @throws Interrupted naming `what` when a signal came
void throw_if_interrupted(const std::string& what);

/// @brief While one is alive, a signal that ends the process at once says `kept` instead of
/// "nothing written" (e.g. the furniture cache, whose shared textures stay for the next run).
/// `kept` must outlive the guard (a string literal).
class InterruptNote {
 public:
  explicit InterruptNote(const char* kept);
  ~InterruptNote();
  InterruptNote(const InterruptNote&) = delete;
  InterruptNote& operator=(const InterruptNote&) = delete;

 private:
  const char* previous_;
};

/// @brief While registered, a temp file or staging folder is removed (with everything in it) when
/// a signal ends the process at once, so an interrupted `gen`, `pano` or `experiment` leaves no
/// staging folder or half-written temp file (removed a moment after the process has ended, when its
/// threads can no longer write into them). core/atomic_file registers what it makes and forgets
/// it once renamed into place or removed. Best effort: up to 256 paths at a time.
void register_temp_path(const std::filesystem::path& path);
/// @brief The same for an output's lock file (core/output_path.h), which the handler unlinks
/// itself, before the process ends and its lock is released (a removal after that could delete
/// the lock file of a run that took it in between).
void register_lock_path(const std::filesystem::path& path);
/// @brief Forgets a path of either kind.
void forget_temp_path(const std::filesystem::path& path);

}  // namespace toponav
