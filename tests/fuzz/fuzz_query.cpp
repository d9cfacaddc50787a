// libFuzzer target: the query language (engine/query.hpp) with the product's catalog. Any text
// must either parse or throw QueryError; a parsed query must evaluate over an index table.
#include <cstddef>
#include <cstdint>
#include <string>

#include "components/catalog.hpp"
#include "engine/query.hpp"
#include "engine/store/index_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const freehoi::Query q(text, freehoi::component_catalog());
    (void)q.columns();
    const freehoi::IndexTable empty;
    (void)q.evaluate(empty);
  } catch (const freehoi::QueryError&) {
  }
  return 0;
}
