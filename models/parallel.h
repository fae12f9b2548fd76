#pragma once
/// @file
/// @brief A minimal parallel loop over independent items (batch samples).
///
/// Each index writes only its own outputs, and any reduction over indices is done afterwards in
/// index order, so results are bitwise identical for every thread count.
#include <functional>

namespace toponav::models {

/// Threads used by parallel_for (default: the hardware's, at least 1).
int num_threads();
/// Sets the thread count; n ≤ 0 restores the default.
void set_num_threads(int n);
/// Calls body(i) for i in [0, n), spread over num_threads() threads; returns when all are done.
/// An exception thrown by body is rethrown on the calling thread (that of the lowest index when
/// several throw) after every thread has finished.
void parallel_for(int n, const std::function<void(int)>& body);

}  // namespace toponav::models
