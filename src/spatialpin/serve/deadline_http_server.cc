#include "spatialpin/serve/deadline_http_server.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace spatialpin::serve {
namespace {

using Clock = std::chrono::steady_clock;

thread_local bool request_timed_out = false;  // each connection is served on one thread

std::chrono::microseconds Duration(time_t sec, time_t usec) {
  return std::chrono::seconds(sec) + std::chrono::microseconds(usec);
}

// One connection's socket as httplib reads and writes it (its own
// SocketStream is not in the installed header): buffered reads, and every
// wait ends at the earlier of the per-read/write timeout and the request's deadline.
class DeadlineStream final : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, const std::atomic<socket_t>& server_sock, Clock::duration read_timeout,
                 Clock::duration write_timeout, Clock::duration request_timeout)
      : sock_(sock),
        server_sock_(server_sock),
        read_timeout_(read_timeout),
        write_timeout_(write_timeout),
        request_timeout_(request_timeout) {}

  // Waits up to `idle` for the next request's first byte; false when none comes (or the server stops).
  bool AwaitRequest(Clock::duration idle) {
    if (pos_ == end_ && !Wait(POLLIN, Clock::now() + idle)) return false;
    read_deadline_ = Clock::now() + request_timeout_;
    write_deadline_.reset();
    request_timed_out = false;
    return true;
  }

  bool is_readable() const override { return pos_ < end_ || Wait(POLLIN, ReadUntil()); }
  bool is_writable() const override { return Wait(POLLOUT, WriteUntil()); }

  ssize_t read(char* ptr, size_t size) override {
    if (pos_ == end_) {
      const Clock::time_point until = ReadUntil();
      if (!Wait(POLLIN, until)) {
        request_timed_out = until == read_deadline_;
        return -1;
      }
      ssize_t n;
      do {
        n = ::recv(sock_, buffer_.data(), buffer_.size(), 0);
      } while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      pos_ = 0;
      end_ = static_cast<size_t>(n);
    }
    const size_t n = std::min(size, end_ - pos_);
    std::memcpy(ptr, buffer_.data() + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    ssize_t n;
    do {
      n = ::send(sock_, ptr, size, MSG_NOSIGNAL);  // a client gone is an error, not SIGPIPE
    } while (n < 0 && errno == EINTR);
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { Address(true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { Address(false, ip, port); }
  socket_t socket() const override { return sock_; }

 private:
  Clock::time_point ReadUntil() const { return std::min(Clock::now() + read_timeout_, read_deadline_); }
  Clock::time_point WriteUntil() const {
    if (!write_deadline_) write_deadline_ = Clock::now() + request_timeout_;  // the reply's first byte
    return std::min(Clock::now() + write_timeout_, *write_deadline_);
  }

  // Polls in short slices so that a read also ends when the server stops
  // (writes go on: they finish a reply to a request already received).
  bool Wait(short events, Clock::time_point until) const {
    while (events == POLLOUT || server_sock_ != INVALID_SOCKET) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(until - Clock::now()).count();
      if (left <= 0) return false;
      pollfd p{sock_, events, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(std::clamp<long long>(left, 1, 100)));
      if (ready > 0) return true;  // readable, writable, or an error that recv/send report
      if (ready < 0 && errno != EINTR) return false;
    }
    return false;
  }

  void Address(bool peer, std::string& ip, int& port) const {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    auto* a = reinterpret_cast<sockaddr*>(&addr);
    if ((peer ? ::getpeername(sock_, a, &len) : ::getsockname(sock_, a, &len)) != 0) return;
    std::array<char, NI_MAXHOST> host{};
    std::array<char, NI_MAXSERV> service{};
    if (::getnameinfo(a, len, host.data(), host.size(), service.data(), service.size(),
                      NI_NUMERICHOST | NI_NUMERICSERV) != 0)
      return;
    ip = host.data();
    port = std::atoi(service.data());
  }

  socket_t sock_;
  const std::atomic<socket_t>& server_sock_;
  Clock::duration read_timeout_, write_timeout_, request_timeout_;
  Clock::time_point read_deadline_ = Clock::now();
  mutable std::optional<Clock::time_point> write_deadline_;
  std::array<char, 16 * 1024> buffer_{};
  size_t pos_ = 0, end_ = 0;
};

}  // namespace

bool DeadlineHttpServer::RequestTimedOut() { return request_timed_out; }

// httplib's keep-alive loop (at most keep_alive_max_count_ requests, each
// awaited keep_alive_timeout_sec_), over the stream above.
bool DeadlineHttpServer::process_and_close_socket(socket_t sock) {
  DeadlineStream stream(sock, svr_sock_, Duration(read_timeout_sec_, read_timeout_usec_),
                        Duration(write_timeout_sec_, write_timeout_usec_), request_timeout_);
  bool ok = false;
  for (size_t left = keep_alive_max_count_; left > 0 && svr_sock_ != INVALID_SOCKET; --left) {
    if (!stream.AwaitRequest(std::chrono::seconds(keep_alive_timeout_sec_))) break;
    bool closed = false;
    ok = process_request(stream, left == 1, closed, nullptr);
    if (!ok || closed || request_timed_out) break;  // what a timed-out client sends next is not a request
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace spatialpin::serve
