#pragma once
// The one-line message of the toponav::Error a call throws (tests of error messages).
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace toponav::test {

/// The message of the Error `f` throws; fails the test when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const toponav::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no toponav::Error thrown";
  return "";
}

}  // namespace toponav::test
