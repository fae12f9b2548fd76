#pragma once
/// @file
/// @brief The error policy of models/: checked exceptions at I/O edges (weight files), one line
/// each (core/error.h).
#include "core/error.h"

namespace toponav::models {

using Error = toponav::Error;

}  // namespace toponav::models
