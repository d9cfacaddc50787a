#include "cli/print.hpp"

#include <cstdio>

#include "cli/command.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {

std::string human_bytes(std::uint64_t b) {
  char buf[32];
  if (b >= (1ull << 30))
    std::snprintf(buf, sizeof buf, "%.2f GiB", b / double(1ull << 30));
  else if (b >= (1ull << 20))
    std::snprintf(buf, sizeof buf, "%.2f MiB", b / double(1ull << 20));
  else if (b >= (1ull << 10))
    std::snprintf(buf, sizeof buf, "%.1f KiB", b / double(1ull << 10));
  else
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(b));
  return buf;
}

void print_duplicates(const std::vector<std::string>& duplicates) {
  for (const auto& d : duplicates) std::printf("not stored: %s\n", d.c_str());
}

namespace {

std::string field_list(const ComponentSchema& schema) {
  std::string fields;
  for (const auto& f : schema.fields) {
    std::string type;
    if (f.kind == FieldKind::kString) {
      type = "str";
    } else if (f.kind == FieldKind::kStringList) {
      type = "str[*]";
    } else {
      std::string shape;
      for (auto d : f.shape)
        shape += (shape.empty() ? "" : ",") + (d < 0 ? std::string("*") : std::to_string(d));
      type = std::string(dtype_name(f.dtype)) + (shape.empty() ? "" : "[" + shape + "]");
    }
    const bool text = f.kind == FieldKind::kString || f.kind == FieldKind::kStringList;
    fields += (fields.empty() ? "" : " ") + f.name + ":" + type +
              (f.unit.empty() || text ? "" : "(" + f.unit + ")");
  }
  return fields;
}

}  // namespace

void print_store_summary(const StoreSummary& s) {
  const StoreInfo& info = s.info;
  std::printf("store      %s\n", s.store.c_str());
  std::printf("entities   %zu (%zu failed)\n", info.entities, info.failed);
  std::printf("shards     %zu, %s on disk%s\n", info.shards, human_bytes(info.file_bytes).c_str(),
              s.verified ? ", every row verified" : "");
  std::printf("\n%-14s %9s %7s %12s %12s  fields\n", "component", "entities", "schema", "stored",
              "raw");
  for (const auto& c : info.components) {
    if (!c.entities) continue;
    std::printf("%-14s %9zu %7d %12s %12s  %s\n", c.name.c_str(), c.entities, c.schema_version,
                human_bytes(c.stored_bytes).c_str(), human_bytes(c.raw_bytes).c_str(),
                field_list(*c.schema).c_str());
  }
  if (!s.failures.empty()) std::printf("\nfailures:\n");
  for (const auto& f : s.failures) std::printf("  %s\n", f.c_str());
}

int report_interrupted(const std::string& store) {
  std::fprintf(stderr,
               "freehoi: interrupted; the store %s is closed and consistent, run again with "
               "--resume to finish\n",
               store.c_str());
  return kExitInterrupted;
}

}  // namespace freehoi
