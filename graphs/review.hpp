// `freehoi review STORE`: the review page (systems/review/review_server.hpp) served until
// Ctrl-C.
#pragma once

#include <functional>
#include <string>

#include "systems/review/review_server.hpp"

namespace freehoi {

// Binds (throws std::runtime_error, "port P is in use" among them), calls on_ready with the
// page's URL and whether it listens beyond loopback, then serves until interrupted().
void serve_review(const std::string& store, const ReviewServerOptions& options,
                  const std::function<void(const std::string& url, bool exposed)>& on_ready);

}  // namespace freehoi
