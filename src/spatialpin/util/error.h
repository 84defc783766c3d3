#pragma once

#include <stdexcept>
#include <string>

namespace spatialpin {

// The one exception type the library throws for bad input or a failed stage.
// Messages name the file, object or backend and what was expected, so the CLI
// can print them as they are.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace spatialpin
