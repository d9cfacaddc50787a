// freehoi query STORE... --where EXPR: the ids of the matching entities.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {
namespace {

class QueryCommand : public Command {
 public:
  std::string name() const override { return "query"; }
  std::string help() const override {
    return "ids of the entities matching an expression (the query language: engine/query.hpp)";
  }
  void add_flags(CLI::App& c) override {
    require(
        c.add_option("STORE", stores_, "store directories (several: the matches of each in turn)"));
    require(c.add_option("--where", where_,
                         "e.g. 'group=push and label:0', 'object=bunny', 'status=failed', "
                         "'has:ObjectPoints', 'split=train', 'label=0b0000011'"));
    c.add_flag("--json", json_, "one JSON object per line instead of bare ids");
  }
  int run() override {
    for (const auto& store : stores_) {
      const QueryMatches m = query_store(store, where_, json_);
      if (!json_) {
        for (EntityId id : m.ids) std::printf("%llu\n", static_cast<unsigned long long>(id));
        continue;
      }
      for (nlohmann::json row : m.rows) {
        if (stores_.size() > 1) row["store"] = store;
        std::cout << row.dump() << "\n";
      }
    }
    return 0;
  }

 private:
  std::vector<std::string> stores_;
  std::string where_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_query_command() { return std::make_unique<QueryCommand>(); }

}  // namespace freehoi
