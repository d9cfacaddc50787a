// An httplib::Server behind a listener that slow or hostile clients cannot starve.
//
// cpp-httplib 0.11's own listener shares its port with any other process that binds it
// (SO_REUSEPORT), serves connections from a fixed pool of threads, and only times out each
// read: a client that sends half a request and waits holds a thread for the read timeout,
// and one that trickles a byte at a time holds it forever. So 60 idle connections made the
// review page unreachable. This listener, written here because the packaged library has no
// such limits:
//   - binds without SO_REUSEPORT, so a port already in use is an error (PortInUse);
//   - serves each connection on a thread of its own, at most `max_connections` at once; a
//     connection beyond that is answered 503 at once and closed;
//   - gives each connection `request_seconds` in all to deliver its request (line, headers
//     and body), however slowly the bytes come, then closes it;
//   - serves one request per connection (Connection: close), so the deadline is a request's.
// Routes, handlers and the payload limit are httplib::Server's own (set them as usual);
// httplib does the parsing and the answering through Server::process_request.
// Include only from the file that serves (httplib.h is a heavy header).
#pragma once

#include <httplib.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>

namespace freehoi {

struct ListenerLimits {
  int max_connections = 64;     // served at once; more are answered 503
  double request_seconds = 10;  // from accept to the last byte of the request (s)
  double write_seconds = 30;    // to send the response (s)
};

// 32 random hex digits (std::random_device): a per-run token for a local server's URLs.
std::string random_hex_token();

class PortInUse : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GuardedHttpServer : public httplib::Server {
 public:
  explicit GuardedHttpServer(const ListenerLimits& limits) : limits_(limits) {}
  ~GuardedHttpServer() override;

  // Binds host:port (port 0: a free port) and listens; returns the port. Throws PortInUse
  // ("port P is in use") when another socket holds it, std::runtime_error for anything else
  // (an address that does not resolve, no permission).
  int bind_and_listen(const std::string& host, int port);
  // True when the bound address is a loopback address (127.0.0.0/8 or ::1).
  bool loopback_only() const { return loopback_; }

  // Accepts and serves connections until stop_serving(); then waits for the connections in
  // service to end (each ends within its deadlines).
  void serve();
  // Callable from any thread (a signal handler's thread included).
  void stop_serving() { stopping_ = true; }

 private:
  void serve_connection(int fd);

  ListenerLimits limits_;
  int listen_fd_ = -1;
  bool loopback_ = true;
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  std::condition_variable idle_;
  int active_ = 0;  // connections in service (guarded by mutex_)
};

}  // namespace freehoi
