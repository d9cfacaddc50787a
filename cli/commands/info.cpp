// freehoi info STORE...: entities, components, sizes and schemas of stores.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "cli/print.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {
namespace {

class Info : public Command {
 public:
  std::string name() const override { return "info"; }
  std::string help() const override { return "entities, components, sizes and schemas of a store"; }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", stores_, "store directories (several: each, then the totals)"));
    c.add_flag("--json", json_, "print JSON");
    c.add_flag("--verify", verify_, "read and check every row of every component");
  }
  int run() override {
    nlohmann::json all = nlohmann::json::array();
    StoreInfo totals;
    for (std::size_t i = 0; i < stores_.size(); ++i) {
      const StoreSummary s = summarize_store(stores_[i], verify_);
      totals.entities += s.info.entities;
      totals.failed += s.info.failed;
      totals.shards += s.info.shards;
      totals.file_bytes += s.info.file_bytes;
      if (json_) {
        all.push_back(s.json());
        continue;
      }
      if (i) std::printf("\n");
      print_store_summary(s);
    }
    if (json_)
      std::cout << (stores_.size() == 1 ? all[0] : all).dump(2) << "\n";
    else if (stores_.size() > 1)
      std::printf("\ntotal      %zu stores: %zu entities (%zu failed), %zu shards, %s on disk\n",
                  stores_.size(), totals.entities, totals.failed, totals.shards,
                  human_bytes(totals.file_bytes).c_str());
    return 0;
  }

 private:
  std::vector<std::string> stores_;
  bool json_ = false, verify_ = false;
};

}  // namespace

std::unique_ptr<Command> make_info_command() { return std::make_unique<Info>(); }

}  // namespace freehoi
