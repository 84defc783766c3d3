#pragma once

#include <exception>

namespace spatialpin {

// Thrown by a progress callback (SceneProgress) to stop the pipeline where it
// reports: between stages and before each object. Deliberately not a
// spatialpin::Error, so the stages that keep going past one failed object do
// not absorb it; it leaves Reconstruct with nothing written.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "cancelled"; }
};

}  // namespace spatialpin
