#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace spatialpin::serve {

// A request the server refuses: the HTTP status and the body
// {"error": {"code", "message"}} it answers with.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }

 private:
  int status_;
  std::string code_;
};

inline nlohmann::json ErrorBody(const std::string& code, const std::string& message) {
  return {{"error", {{"code", code}, {"message", message}}}};
}

}  // namespace spatialpin::serve
