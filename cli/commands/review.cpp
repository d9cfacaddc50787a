// freehoi review STORE: the manual-inspection page, served on this machine.
#include "graphs/review.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"

namespace freehoi {
namespace {

class Review : public Command {
 public:
  std::string name() const override { return "review"; }
  std::string help() const override {
    return "serve a local review page of a store: grid of renders, captions, metrics and failure "
           "reasons, filters (the query language), accept / reject / note by keyboard; decisions "
           "go to append-only review shards that query sees (review=accepted)";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "the store"));
    c.add_option("--port", o_.port, "port; 0 = any free port");
    c.add_option("--host", o_.host,
                 "address to listen on (127.0.0.1: this machine only; any other address serves "
                 "the network, with a warning)");
    c.add_option("--token", o_.token, "the access token (\"\": 32 random hex digits)");
  }
  int run() override {
    serve_review(store_, o_, [&](const std::string& url, bool exposed) {
      if (exposed)
        std::fprintf(stderr,
                     "freehoi review: warning: --host %s is not a loopback address: every "
                     "machine that reaches this one can connect, and anyone with the URL (its "
                     "token) can read the store and record decisions\n",
                     o_.host.c_str());
      std::printf(
          "freehoi review: serving %s\n  %s\n(Ctrl-C stops; decisions are saved as they are "
          "made)\n",
          store_.c_str(), url.c_str());
      std::fflush(stdout);
    });
    return 0;
  }

 private:
  std::string store_;
  ReviewServerOptions o_;
};

}  // namespace

std::unique_ptr<Command> make_review_command() { return std::make_unique<Review>(); }

}  // namespace freehoi
