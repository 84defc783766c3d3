#pragma once

#include <httplib.h>  // include last: after OpenCV and Eigen

#include <chrono>

namespace spatialpin::serve {

// cpp-httplib's server whose connections have a deadline per request, not
// only per read: httplib's read timeout restarts with every byte, so a client
// trickling one byte every few seconds (slow loris) would hold its connection
// thread for as long as it likes. Here a request must arrive whole within
// the request timeout of its first byte, and its reply must be taken within
// the same time of the reply's first byte; the computing between them is
// bounded by the stages' own budgets. Reads also end when the server stops,
// so a stop waits only for requests already received.
class DeadlineHttpServer : public httplib::Server {
 public:
  void set_request_timeout(std::chrono::milliseconds timeout) { request_timeout_ = timeout; }
  // On a connection's thread (in a handler, the error handler or the
  // logger): whether its current request's deadline passed while it was read.
  static bool RequestTimedOut();

 private:
  bool process_and_close_socket(socket_t sock) override;

  std::chrono::milliseconds request_timeout_{std::chrono::seconds(60)};
};

}  // namespace spatialpin::serve
