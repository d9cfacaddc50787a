#include "graphs/inspect_store.hpp"

#include <map>

#include "components/catalog.hpp"
#include "engine/entity_json.hpp"
#include "engine/failure.hpp"
#include "engine/provenance.hpp"
#include "engine/source_file.hpp"
#include "engine/store/review_shards.hpp"

namespace freehoi {

nlohmann::json StoreSummary::json() const {
  nlohmann::json j;
  j["store"] = store;
  j["entities"] = info.entities;
  j["failed"] = info.failed;
  j["shards"] = info.shards;
  j["file_bytes"] = info.file_bytes;
  for (const auto& c : info.components) {
    if (!c.entities) continue;
    j["components"][c.name] = {{"entities", c.entities},
                               {"schema_version", c.schema_version},
                               {"stored_bytes", c.stored_bytes},
                               {"raw_bytes", c.raw_bytes},
                               {"schema", nlohmann::json::parse(c.schema->to_json())}};
  }
  return j;
}

StoreSummary summarize_store(const std::string& store, bool verify, std::size_t max_failures) {
  StoreReader reader(store, component_catalog());
  StoreSummary s;
  s.store = store;
  if (verify) reader.verify();
  s.verified = verify;
  s.info = reader.info();
  const IndexTable index = reader.load_index(kIndexStatus);
  EntityRecord rec;
  const std::vector<std::string> only{"Failure", "SourceFile"};
  for (std::size_t i = 0; i < index.size() && s.failures.size() < max_failures; ++i) {
    if (!index.status[i]) continue;
    reader.read(index.entity_id[i], rec, &only);
    const auto* src = rec.find<SourceFile>();
    if (const auto* f = rec.find<Failure>())
      s.failures.push_back(failure_line(rec.id(), src ? src->key : "", *f));
  }
  return s;
}

QueryMatches query_store(const std::string& store, const std::string& where, bool rows) {
  const Query q(where, component_catalog());
  StoreReader reader(store, component_catalog());
  const IndexTable index = reader.load_index(rows ? kIndexAll : q.columns());
  const auto mask = q.evaluate(index);
  QueryMatches m;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    m.ids.push_back(index.entity_id[i]);
    if (!rows) continue;
    nlohmann::json j;
    j["id"] = std::to_string(index.entity_id[i]);
    for (const auto& c : index.columns) {
      if (c.def->kind == IndexColumn::Kind::kBits)
        j[c.def->name] = c.values[i];
      else
        j[c.def->name] = c.text(i);
    }
    j["status"] = index.status[i] ? "failed" : "ok";
    j["review"] = review_verdict_name(static_cast<ReviewVerdict>(index.review[i]));
    std::vector<std::string> has;
    for (std::size_t c = 0; c < index.component_names.size(); ++c)
      if (index.presence[i] >> c & 1) has.push_back(index.component_names[c]);
    j["components"] = has;
    m.rows.push_back(std::move(j));
  }
  return m;
}

namespace {

// Long arrays become {"rows": N, "first": [...3 rows]}.
nlohmann::json abbreviate(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = abbreviate(it.value());
    return out;
  }
  if (j.is_array() && j.size() > 6)
    return {{"rows", j.size()},
            {"first", nlohmann::json(std::vector<nlohmann::json>(j.begin(), j.begin() + 3))}};
  return j;
}

}  // namespace

nlohmann::json entity_json(const std::string& store, EntityId id, bool full) {
  StoreReader reader(store, component_catalog());
  EntityRecord rec;
  reader.read(id, rec);
  const nlohmann::json j = entity_to_json(rec, component_catalog());
  return full ? j : abbreviate(j);
}

nlohmann::json schemas_json() {
  nlohmann::json j = nlohmann::json::array();
  for (std::size_t c = 0; c < component_catalog().size(); ++c)
    j.push_back(nlohmann::json::parse(component_catalog().at(c).schema.to_json()));
  return j;
}

std::vector<RecordedRun> recorded_runs(const std::string& store) {
  StoreReader reader(store, component_catalog());
  const std::vector<std::string> only{"Provenance"};
  std::vector<RecordedRun> runs;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  EntityRecord rec;
  for (EntityId id : reader.ids()) {
    reader.read(id, rec, &only);
    const auto* p = rec.find<Provenance>();
    if (!p || p->command.empty()) continue;
    const auto key = std::make_pair(p->command, p->settings);
    auto [it, added] = index.emplace(key, runs.size());
    if (added) runs.push_back({p->command, nlohmann::json::parse(p->settings), p->time_unix_s, 0});
    RecordedRun& r = runs[it->second];
    r.time_unix_s = std::min(r.time_unix_s, p->time_unix_s);
    ++r.entities;
  }
  return runs;
}

}  // namespace freehoi
