#include "graphs/review.hpp"

#include <chrono>
#include <thread>

#include "engine/cancellation.hpp"

namespace freehoi {

void serve_review(const std::string& store, const ReviewServerOptions& options,
                  const std::function<void(const std::string& url, bool exposed)>& on_ready) {
  ReviewServer server(store, options);
  on_ready(server.url(), server.exposed());
  std::thread watch([&] {
    while (!interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.stop();
  });
  server.run();
  request_interrupt();  // the server stopped on its own: let the watcher end too
  watch.join();
}

}  // namespace freehoi
