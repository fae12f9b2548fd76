#pragma once
/// @file
/// @brief The error policy of sim/: checked exceptions at I/O edges, one line each (core/error.h).
#include "core/error.h"

namespace toponav::sim {

using Error = toponav::Error;

}  // namespace toponav::sim
