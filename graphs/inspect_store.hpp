// Looking into a store with the product's catalog: what `freehoi info`, `query`, `show`,
// `schema` and `rerun` print or use. Typed results; the CLI formats them.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/query.hpp"  // QueryError: a bad --where (the CLI exits 2)
#include "engine/store/store_reader.hpp"

namespace freehoi {

struct StoreSummary {
  std::string store;
  StoreInfo info;
  bool verified = false;              // every row read and checked (--verify)
  std::vector<std::string> failures;  // failure_line() of the first failed entities
  nlohmann::json json() const;        // `freehoi info --json`
};

// Opens the store (and with `verify`, reads and checks every row); up to `max_failures` failure
// lines. Throws h5::StoreError naming the shard, entity, component and field at fault.
StoreSummary summarize_store(const std::string& store, bool verify, std::size_t max_failures = 10);

// The ids matching `where`, in store order (throws QueryError for a bad expression); with
// `rows`, each match's index row as JSON: id (a string: ids exceed JSON's safe integers),
// the catalog's columns, status, review, components.
struct QueryMatches {
  std::vector<EntityId> ids;
  std::vector<nlohmann::json> rows;
};
QueryMatches query_store(const std::string& store, const std::string& where, bool rows);

// One entity's components as JSON (engine/entity_json.hpp); long arrays abbreviated to their
// row count and first rows unless `full`.
nlohmann::json entity_json(const std::string& store, EntityId id, bool full);

// Every component's schema (the catalog's), as JSON.
nlohmann::json schemas_json();

// What a store's Provenance says ran it: the distinct commands with their settings (as the
// command line records them: without the output's path and the run settings that do not change
// what is written, so the parts of a --part I/N run, or a resumed run, are one) and the
// earliest Provenance time of each, in store order.
struct RecordedRun {
  std::string command;
  nlohmann::json settings;
  std::int64_t time_unix_s = 0;
  std::size_t entities = 0;
};
std::vector<RecordedRun> recorded_runs(const std::string& store);

}  // namespace freehoi
