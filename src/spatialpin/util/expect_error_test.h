#pragma once

// Test support: what a call's spatialpin::Error says.

#include <filesystem>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/error.h"

namespace spatialpin::testing {

// The message of the spatialpin::Error `fn` throws; "" when it throws none.
inline std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Expects `fn` to throw a spatialpin::Error that names `path` and says `what`.
inline void ExpectErrorNaming(const std::function<void()>& fn, const std::filesystem::path& path,
                              const std::string& what) {
  const std::string message = ErrorOf(fn);
  EXPECT_THAT(message, ::testing::HasSubstr(path.string())) << "no error naming " << path;
  EXPECT_THAT(message, ::testing::HasSubstr(what));
}

}  // namespace spatialpin::testing
