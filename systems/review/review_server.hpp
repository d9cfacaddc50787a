// `freehoi review STORE`: the paper's manual inspection as a local web page.
//
// Serves, on `host:port` (localhost by default), a grid of the store's samples (three-view PNG
// renders with contact heat maps (systems/render/contact_heat.hpp), captions, quality metrics,
// failure reasons, the current verdict), filtered by the query language, and a sample view with
// accept / reject / note, driven by the keyboard. Every decision is committed at once as a new
// review shard (engine/store/review_shards.hpp): nothing is lost when the server is killed, and
// `freehoi query STORE --where review=accepted` sees it.
//
// Security, as Jupyter does it: every request must carry the per-run token (URL parameter
// `token`, which the page passes on), decisions must also carry it in the X-Freehoi-Token
// header (which a page of another origin cannot set without a CORS preflight this server never
// grants), and nothing but the routes below is served: no file of the store or elsewhere is
// reachable by path.
//   GET  /?token=T                      the page
//   GET  /api/samples?token=T&where=E   [{id, key, status, review, note}] of the matching rows
//   GET  /api/sample/ID?token=T         the sample's small components as JSON, and its review
//   GET  /api/render/ID.png?token=T     its three views (PNG)
//   POST /api/decide?token=T            {"id": "ID", "verdict": "accepted", "note": "..."}
// An id the store does not hold is 404; a bad request 400 (413 for a body over the limit).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace freehoi {

struct ReviewServerOptions {
  // Loopback by default. Any other address (0.0.0.0, a LAN address) serves the store to every
  // machine that reaches it: only when given explicitly, and the CLI warns (exposed()).
  std::string host = "127.0.0.1";
  int port = 0;            // 0: any free port (port() tells which)
  std::string token;       // "": 32 random hex digits
  int view_size_px = 260;  // each of the three views of a render
  // Against slow or greedy clients (systems/review/guarded_http_server.hpp):
  int max_connections = 64;               // served at once; more are answered 503
  double request_seconds = 10;            // for a client to send its whole request (s)
  std::size_t max_body_bytes = 64 << 10;  // a larger request body is answered 413
  std::size_t max_note_bytes = 4096;      // a longer note is answered 400

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("host", s.host, "address to listen on; loopback by default");
    v("port", s.port, "0: any free port (port() tells which)");
    v("token", s.token, "\"\": 32 random hex digits");
    v("view_size_px", s.view_size_px, "each of the three views of a render");
    v("max_connections", s.max_connections, "served at once; more are answered 503");
    v("request_seconds", s.request_seconds, "for a client to send its whole request (s)");
    v("max_body_bytes", s.max_body_bytes, "a larger request body is answered 413");
    v("max_note_bytes", s.max_note_bytes, "a longer note is answered 400");
  }
};

class ReviewServer {
 public:
  // Opens the store (throws h5::StoreError) and binds the socket: throws std::runtime_error
  // ("port P is in use" when another server holds it; nothing shares a port).
  ReviewServer(const std::string& store_dir, const ReviewServerOptions& options);
  ~ReviewServer();

  int port() const;
  const std::string& token() const;
  std::string url() const;  // http://host:port/?token=T, an IPv6 host in brackets
  bool exposed() const;     // bound to an address other than loopback

  // Serves until stop() (from another thread or a signal handler's thread).
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace freehoi
