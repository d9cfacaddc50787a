// Queries over the store index: `freehoi query STORE --where EXPR`.
//
// Grammar (words are case-sensitive, `and`/`or`/`not` bind in the usual order):
//   expr   := term { "or" term }
//   term   := factor { "and" factor }
//   factor := "not" factor | "(" expr ")" | test
//   test   := "has:" COMPONENT                  entity has that component
//           | "label:" BIT                      bit BIT (0-6) of the 7-bit label is set
//           | KEY ("=" | "==" | "!=") VALUE
//   KEY    := group | object | split | status | label
//     group  = action group name          object = object category
//     split  = none|train|val|test        status = ok|failed
//     label  = the whole 7-bit label (decimal, or binary as 0b1000001)
//   VALUE  := a word, or a "double-quoted string"
// Examples: group=push and label:0      object="water bottle" or not has:Captions
//
// The parser is hand-written: it is 150 lines and no packaged library parses this little
// language better; expressions are evaluated column-wise over the index (one byte per row).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/store/index_table.hpp"

namespace freehoi {

class QueryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Query {
 public:
  // Parses; throws QueryError with the position of the problem.
  explicit Query(const std::string& expression);
  ~Query();
  Query(Query&&) noexcept;

  // Which index columns evaluation needs (IndexColumn bits).
  std::uint32_t columns() const;
  // One byte per index row: 1 where the row matches. Unknown names match nothing; an unknown
  // component name in has: throws QueryError.
  std::vector<std::uint8_t> evaluate(const IndexTable& index) const;
  // Ids of the matching rows, in store order.
  std::vector<EntityId> select(const IndexTable& index) const;

  struct Node;

 private:
  std::unique_ptr<Node> root_;
};

}  // namespace freehoi
