#pragma once

// A CLI11 check for options that carry free text into JSON outputs (-q):
// text that is not UTF-8 is refused when the command starts, before any
// work that a later JSON dump would throw away.

#include <string>

#include <CLI/CLI.hpp>

#include "spatialpin/util/bounded_text.h"

namespace spatialpin::cli {

inline CLI::Validator Utf8Text() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        // Not quoted back: the terminal would show the bad bytes.
        const auto problem = Utf8Problem(value);
        return problem ? *problem : std::string();  // "byte 8 (0xff) is not UTF-8"
      },
      "UTF-8", "Utf8Text");
}

}  // namespace spatialpin::cli
