#pragma once
/// @file
/// @brief Ctrl-C and SIGTERM for long commands (eval, render): the first signal asks them to stop
/// at the next safe point — between episodes, between frames — and unwind, so no file is left
/// half-written and staging folders are removed by their destructors; a second signal exits at
/// once (exit status 130).
#include <string>

#include "core/error.h"

namespace toponav {

/// @brief The error a command throws when it stops on a signal (the CLI exits with 130).
class Interrupted : public Error {
 public:
  explicit Interrupted(const std::string& what) : Error(what, "interrupted (SIGINT or SIGTERM): nothing written") {}
};

/// @brief Installs the handlers for SIGINT and SIGTERM (once, at program start).
void install_interrupt_handlers();
/// @brief Whether a signal came since the handlers were installed.
bool interrupted();
/// @throws Interrupted naming `what` when a signal came
void throw_if_interrupted(const std::string& what);

}  // namespace toponav
