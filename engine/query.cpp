#include "engine/query.hpp"

#include <cctype>
#include <stdexcept>

#include "engine/store/review_shards.hpp"
#include "engine/utf8.hpp"

namespace freehoi {

struct Query::Node {
  enum Kind { kAnd, kOr, kNot, kHas, kBit, kStatus, kReview, kCompare } kind;
  // kAnd, kOr: two or more operands (a chain `x or y or z` is one node, so a long chain costs
  // no depth); kNot: one.
  std::vector<std::unique_ptr<Node>> operands;
  int column = -1;        // kBit, kCompare: the catalog's index column
  int component = -1;     // kHas: presence bit
  std::string value;      // kCompare on a name column
  std::uint8_t code = 0;  // kBit: the bit; kStatus, kCompare on enum/bits: the code
  bool negate = false;    // for "!="
};

namespace {

struct Token {
  enum Type { kWord, kString, kOpen, kClose, kEq, kNe, kEnd } type;
  std::string text;
  std::size_t pos;
};

// Every byte of a multi-byte UTF-8 character is a word character, so `object=café` is one
// word (python/freehoi/query.py takes every non-ASCII character likewise).
bool word_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 0x80 || std::isalnum(u) || c == '_' || c == ':' || c == '-' || c == '.';
}

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '(' || c == ')') {
      out.push_back({c == '(' ? Token::kOpen : Token::kClose, std::string(1, c), i++});
    } else if (c == '=') {
      const std::size_t p = i;
      i += (i + 1 < s.size() && s[i + 1] == '=') ? 2 : 1;
      out.push_back({Token::kEq, "=", p});
    } else if (c == '!' && i + 1 < s.size() && s[i + 1] == '=') {
      out.push_back({Token::kNe, "!=", i});
      i += 2;
    } else if (c == '"') {
      const std::size_t p = i++;
      std::string text;
      while (i < s.size() && s[i] != '"') text += s[i++];
      if (i == s.size()) throw QueryError("unterminated string at position " + std::to_string(p));
      ++i;
      out.push_back({Token::kString, text, p});
    } else if (word_char(c)) {
      const std::size_t p = i;
      std::string text;
      while (i < s.size() && word_char(s[i])) text += s[i++];
      out.push_back({Token::kWord, text, p});
    } else {
      throw QueryError("unexpected '" + utf8_char_at(s, i) + "' at position " + std::to_string(i));
    }
  }
  out.push_back({Token::kEnd, "", s.size()});
  return out;
}

// Parses a bit field's whole value: decimal or 0b binary, within `bits` bits.
bool parse_bits(const std::string& v, int bits, std::uint8_t* out) {
  const bool bin = v.starts_with("0b");
  const std::string digits = bin ? v.substr(2) : v;
  if (digits.empty() || digits.size() > 10) return false;
  unsigned long n = 0;
  for (char c : digits) {
    const int d = c - '0';
    if (d < 0 || d > (bin ? 1 : 9)) return false;
    n = n * (bin ? 2 : 10) + static_cast<unsigned long>(d);
  }
  if (n >= (1ul << bits)) return false;
  *out = static_cast<std::uint8_t>(n);
  return true;
}

class Parser {
 public:
  Parser(const std::string& s, const ComponentCatalog& catalog) : t_(tokenize(s)), cat_(catalog) {}
  std::unique_ptr<Query::Node> parse() {
    auto n = expr();
    if (peek().type != Token::kEnd) fail("unexpected '" + peek().text + "'");
    return n;
  }

 private:
  using NodeP = std::unique_ptr<Query::Node>;
  using Kind = IndexColumn::Kind;
  const Token& peek() const { return t_[i_]; }
  const Token& take() { return t_[i_++]; }
  bool word(const char* w) const { return peek().type == Token::kWord && peek().text == w; }
  [[noreturn]] void fail(const std::string& what, std::size_t pos) const {
    throw QueryError(what + " at position " + std::to_string(pos));
  }
  [[noreturn]] void fail(const std::string& what) const { fail(what, peek().pos); }
  NodeP node(Query::Node::Kind k) {
    auto n = std::make_unique<Query::Node>();
    n->kind = k;
    return n;
  }
  std::string keys() const {
    std::string k = "status, review";
    for (const auto& c : cat_.index_columns()) k += ", " + c.key;
    return k + ", has:COMPONENT";
  }
  // `kind` joins what `operand` parses, separated by the word `sep`: one n-ary node, or the
  // single operand itself.
  NodeP chain(Query::Node::Kind kind, const char* sep, NodeP (Parser::*operand)()) {
    NodeP first = (this->*operand)();
    if (!word(sep)) return first;
    NodeP n = node(kind);
    n->operands.push_back(std::move(first));
    while (word(sep)) {
      take();
      n->operands.push_back((this->*operand)());
    }
    return n;
  }
  NodeP expr() { return chain(Query::Node::kOr, "or", &Parser::term); }
  NodeP term() { return chain(Query::Node::kAnd, "and", &Parser::factor); }
  // Each "(" and "not" is a level of recursion here and in evaluation: bounded, so that a
  // hostile expression is an error, not a stack overflow.
  void descend(std::size_t pos) {
    if (++depth_ > kMaxQueryDepth)
      fail("more than " + std::to_string(kMaxQueryDepth) + " nested '(' and 'not'", pos);
  }
  NodeP factor() {
    if (word("not")) {
      descend(take().pos);
      NodeP n = node(Query::Node::kNot);
      n->operands.push_back(factor());
      --depth_;
      return n;
    }
    if (peek().type == Token::kOpen) {
      descend(take().pos);
      NodeP n = expr();
      if (peek().type != Token::kClose) fail("expected ')'");
      take();
      --depth_;
      return n;
    }
    if (peek().type != Token::kWord) fail("expected a test");
    const Token tok = take();
    if (const auto colon = tok.text.find(':'); colon != std::string::npos) {
      const std::string key = tok.text.substr(0, colon), arg = tok.text.substr(colon + 1);
      if (key == "has") {
        if (arg.empty()) fail("has: needs a component name", tok.pos);
        auto n = node(Query::Node::kHas);
        n->component = cat_.find(arg);
        if (n->component < 0) fail("has: unknown component '" + arg + "'", tok.pos);
        return n;
      }
      const int c = cat_.find_column(key);
      if (c < 0 || cat_.index_columns()[static_cast<std::size_t>(c)].kind != Kind::kBits)
        fail("'" + key + ":' needs a bit-field key (keys: " + keys() + ")", tok.pos);
      const int bits = cat_.index_columns()[static_cast<std::size_t>(c)].bits;
      auto n = node(Query::Node::kBit);
      n->column = c;
      if (arg.size() != 1 || arg[0] < '0' || arg[0] - '0' >= bits)
        fail(key + ": needs a bit number 0-" + std::to_string(bits - 1), tok.pos);
      n->code = static_cast<std::uint8_t>(arg[0] - '0');
      return n;
    }
    auto n = node(Query::Node::kCompare);
    const IndexColumn* def = nullptr;
    if (tok.text == "status") {
      n->kind = Query::Node::kStatus;
    } else if (tok.text == "review") {
      n->kind = Query::Node::kReview;
    } else {
      n->column = cat_.find_column(tok.text);
      if (n->column < 0) fail("unknown key '" + tok.text + "' (keys: " + keys() + ")", tok.pos);
      def = &cat_.index_columns()[static_cast<std::size_t>(n->column)];
    }
    if (peek().type != Token::kEq && peek().type != Token::kNe) fail("expected = or !=");
    n->negate = take().type == Token::kNe;
    if (peek().type != Token::kWord && peek().type != Token::kString) fail("expected a value");
    n->value = take().text;
    if (n->kind == Query::Node::kReview) {
      try {
        n->code = static_cast<std::uint8_t>(parse_review_verdict(n->value));
      } catch (const std::invalid_argument&) {
        fail("review must be none, accepted or rejected");
      }
    } else if (!def) {
      if (n->value != "ok" && n->value != "failed") fail("status must be ok or failed");
      n->code = n->value == "failed" ? 1 : 0;
    } else if (def->kind == Kind::kEnum) {
      bool found = false;
      for (std::size_t v = 0; v < def->values.size(); ++v)
        if (def->values[v] == n->value) n->code = static_cast<std::uint8_t>(v), found = true;
      if (!found) {
        std::string names;
        for (const auto& v : def->values) names += (names.empty() ? "" : ", ") + v;
        fail(def->key + " must be one of " + names);
      }
    } else if (def->kind == Kind::kBits) {
      if (!parse_bits(n->value, def->bits, &n->code))
        fail(def->key + " must be a number 0-" + std::to_string((1 << def->bits) - 1));
    }
    return n;
  }

  std::vector<Token> t_;
  const ComponentCatalog& cat_;
  std::size_t i_ = 0;
  int depth_ = 0;  // "(" and "not" open around the current position
};

IndexSelection columns_of(const Query::Node& n) {
  switch (n.kind) {
    case Query::Node::kAnd:
    case Query::Node::kOr:
    case Query::Node::kNot: {
      IndexSelection s = 0;
      for (const auto& o : n.operands) s |= columns_of(*o);
      return s;
    }
    case Query::Node::kHas:
      return kIndexPresence;
    case Query::Node::kStatus:
      return kIndexStatus;
    case Query::Node::kReview:
      return kIndexReview;
    case Query::Node::kBit:
    case Query::Node::kCompare:
      return index_column_bit(static_cast<std::size_t>(n.column));
  }
  return 0;
}

template <class T, class Pred>
void fill_mask(std::vector<std::uint8_t>& out, const std::vector<T>& col, Pred pred) {
  const std::size_t n = out.size();
  const T* c = col.data();
  std::uint8_t* o = out.data();
  for (std::size_t i = 0; i < n; ++i) o[i] = pred(c[i]) ? 1 : 0;
}

void eval(const Query::Node& n, const IndexTable& t, std::vector<std::uint8_t>& out) {
  const std::size_t rows = t.size();
  out.assign(rows, 0);
  auto need = [&](std::size_t have, const std::string& what) {
    if (have != rows) throw QueryError("index column " + what + " was not loaded");
  };
  const bool neg = n.negate;
  switch (n.kind) {
    case Query::Node::kAnd:
    case Query::Node::kOr: {
      std::vector<std::uint8_t> b;
      eval(*n.operands[0], t, out);
      for (std::size_t k = 1; k < n.operands.size(); ++k) {
        eval(*n.operands[k], t, b);
        if (n.kind == Query::Node::kAnd)
          for (std::size_t i = 0; i < rows; ++i) out[i] &= b[i];
        else
          for (std::size_t i = 0; i < rows; ++i) out[i] |= b[i];
      }
      return;
    }
    case Query::Node::kNot:
      eval(*n.operands[0], t, out);
      for (auto& v : out) v ^= 1;
      return;
    case Query::Node::kHas: {
      need(t.presence.size(), "presence");
      const std::uint64_t m = std::uint64_t{1} << n.component;
      fill_mask(out, t.presence, [m](std::uint64_t p) { return (p & m) != 0; });
      return;
    }
    case Query::Node::kStatus: {
      need(t.status.size(), "status");
      const std::uint8_t v = n.code;
      fill_mask(out, t.status, [v, neg](std::uint8_t s) { return (s == v) != neg; });
      return;
    }
    case Query::Node::kReview: {
      need(t.review.size(), "review");
      const std::uint8_t v = n.code;
      fill_mask(out, t.review, [v, neg](std::uint8_t s) { return (s == v) != neg; });
      return;
    }
    case Query::Node::kBit:
    case Query::Node::kCompare:
      break;
  }
  if (static_cast<std::size_t>(n.column) >= t.columns.size())
    throw QueryError("the index has no column for this query");
  const IndexTable::Column& col = t.columns[static_cast<std::size_t>(n.column)];
  const std::string& name = col.def ? col.def->name : "?";
  if (n.kind == Query::Node::kBit) {
    need(col.values.size(), name);
    const std::uint8_t m = static_cast<std::uint8_t>(1u << n.code);
    fill_mask(out, col.values, [m](std::uint8_t l) { return (l & m) != 0; });
  } else if (col.def->kind == IndexColumn::Kind::kName) {
    need(col.codes.size(), name);
    std::int32_t code = -2;  // matches nothing
    for (std::size_t i = 0; i < col.names.size(); ++i)
      if (col.names[i] == n.value) code = static_cast<std::int32_t>(i);
    fill_mask(out, col.codes, [code, neg](std::int32_t c) { return (c == code) != neg; });
  } else {
    need(col.values.size(), name);
    const std::uint8_t v = n.code;
    fill_mask(out, col.values, [v, neg](std::uint8_t s) { return (s == v) != neg; });
  }
}

}  // namespace

Query::Query(const std::string& expression, const ComponentCatalog& catalog)
    : root_(Parser(expression, catalog).parse()) {}
Query::~Query() = default;
Query::Query(Query&&) noexcept = default;

IndexSelection Query::columns() const { return columns_of(*root_); }

std::vector<std::uint8_t> Query::evaluate(const IndexTable& index) const {
  std::vector<std::uint8_t> out;
  eval(*root_, index, out);
  return out;
}

std::vector<EntityId> Query::select(const IndexTable& index) const {
  const auto mask = evaluate(index);
  std::vector<EntityId> ids;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) ids.push_back(index.entity_id[i]);
  return ids;
}

}  // namespace freehoi
