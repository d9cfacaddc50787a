// Queries over the store index: `freehoi query STORE --where EXPR`.
//
// Grammar (words are case-sensitive, `and`/`or`/`not` bind in the usual order):
//   expr   := term { "or" term }
//   term   := factor { "and" factor }
//   factor := "not" factor | "(" expr ")" | test
//   test   := "has:" COMPONENT                  entity has that component
//           | KEY ":" BIT                       bit BIT of a bit-field column is set
//           | KEY ("=" | "==" | "!=") VALUE
//   KEY    := status (ok|failed, the engine's), review (none|accepted|rejected, the engine's:
//             the verdicts of `freehoi review`, engine/store/review_shards.hpp) or the key of one
//             of the catalog's index columns (engine/index_column.hpp): a name column compares
//             strings, an enum column its value names, a bit field its whole value (decimal or 0b
//             binary)
//   VALUE  := a word, or a "double-quoted string"
// Words are ASCII letters, digits and _:-. plus any non-ASCII (UTF-8) character. At most
// kMaxQueryDepth "(" and "not" may be open at once (a chain of `or` / `and` costs no depth):
// deeper is a QueryError, never a stack overflow.
// With the product's catalog: group=push and label:0      object="water bottle" or not has:Captions
//
// The parser is hand-written: it is 150 lines and no packaged library parses this little
// language better; expressions are evaluated column-wise over the index (one byte per row).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/catalog.hpp"
#include "engine/store/index_table.hpp"

namespace freehoi {

inline constexpr int kMaxQueryDepth = 100;

class QueryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Query {
 public:
  // Parses against the catalog's keys and components; throws QueryError with the position of
  // the problem. The catalog must outlive the query.
  Query(const std::string& expression, const ComponentCatalog& catalog);
  ~Query();
  Query(Query&&) noexcept;

  // Which parts of the index evaluation needs.
  IndexSelection columns() const;
  // One byte per index row: 1 where the row matches. Names absent from the index match nothing.
  std::vector<std::uint8_t> evaluate(const IndexTable& index) const;
  // Ids of the matching rows, in store order.
  std::vector<EntityId> select(const IndexTable& index) const;

  struct Node;

 private:
  std::unique_ptr<Node> root_;
};

}  // namespace freehoi
