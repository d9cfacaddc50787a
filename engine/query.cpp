#include "engine/query.hpp"

#include <cctype>

#include "components/split.hpp"

namespace freehoi {

struct Query::Node {
  enum Kind { kAnd, kOr, kNot, kHas, kLabelBit, kCompare } kind;
  std::unique_ptr<Node> a, b;
  std::string key, value;
  bool negate = false;  // for "!="
};

namespace {

struct Token {
  enum Type { kWord, kString, kOpen, kClose, kEq, kNe, kEnd } type;
  std::string text;
  std::size_t pos;
};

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
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' ||
               c == '.') {
      const std::size_t p = i;
      std::string text;
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' ||
                              s[i] == ':' || s[i] == '-' || s[i] == '.'))
        text += s[i++];
      out.push_back({Token::kWord, text, p});
    } else {
      throw QueryError(std::string("unexpected '") + c + "' at position " + std::to_string(i));
    }
  }
  out.push_back({Token::kEnd, "", s.size()});
  return out;
}

class Parser {
 public:
  explicit Parser(const std::string& s) : t_(tokenize(s)) {}
  std::unique_ptr<Query::Node> parse() {
    auto n = expr();
    if (peek().type != Token::kEnd) fail("unexpected '" + peek().text + "'");
    return n;
  }

 private:
  using NodeP = std::unique_ptr<Query::Node>;
  const Token& peek() const { return t_[i_]; }
  const Token& take() { return t_[i_++]; }
  bool word(const char* w) const { return peek().type == Token::kWord && peek().text == w; }
  [[noreturn]] void fail(const std::string& what) const {
    throw QueryError(what + " at position " + std::to_string(peek().pos));
  }
  NodeP binary(Query::Node::Kind k, NodeP a, NodeP b) {
    auto n = std::make_unique<Query::Node>();
    n->kind = k;
    n->a = std::move(a);
    n->b = std::move(b);
    return n;
  }
  NodeP expr() {
    NodeP n = term();
    while (word("or")) {
      take();
      n = binary(Query::Node::kOr, std::move(n), term());
    }
    return n;
  }
  NodeP term() {
    NodeP n = factor();
    while (word("and")) {
      take();
      n = binary(Query::Node::kAnd, std::move(n), factor());
    }
    return n;
  }
  NodeP factor() {
    if (word("not")) {
      take();
      return binary(Query::Node::kNot, factor(), nullptr);
    }
    if (peek().type == Token::kOpen) {
      take();
      NodeP n = expr();
      if (peek().type != Token::kClose) fail("expected ')'");
      take();
      return n;
    }
    if (peek().type != Token::kWord) fail("expected a test");
    const Token tok = take();
    auto n = std::make_unique<Query::Node>();
    if (tok.text.starts_with("has:")) {
      n->kind = Query::Node::kHas;
      n->value = tok.text.substr(4);
      if (n->value.empty()) fail("has: needs a component name");
      return n;
    }
    if (tok.text.starts_with("label:")) {
      n->kind = Query::Node::kLabelBit;
      n->value = tok.text.substr(6);
      if (n->value.size() != 1 || n->value[0] < '0' || n->value[0] > '6')
        fail("label: needs a bit number 0-6");
      return n;
    }
    static const char* kKeys[] = {"group", "object", "split", "status", "label"};
    bool known = false;
    for (const char* k : kKeys) known |= tok.text == k;
    if (!known)
      throw QueryError("unknown key '" + tok.text + "' at position " + std::to_string(tok.pos) +
                       " (keys: group, object, split, status, label, has:NAME, label:BIT)");
    n->kind = Query::Node::kCompare;
    n->key = tok.text;
    if (peek().type != Token::kEq && peek().type != Token::kNe) fail("expected = or !=");
    n->negate = take().type == Token::kNe;
    if (peek().type != Token::kWord && peek().type != Token::kString) fail("expected a value");
    n->value = take().text;
    if (n->key == "split") {
      std::uint8_t v;
      if (!parse_split(n->value, &v)) fail("split must be none, train, val or test");
    } else if (n->key == "status" && n->value != "ok" && n->value != "failed") {
      fail("status must be ok or failed");
    } else if (n->key == "label") {
      try {
        const bool bin = n->value.starts_with("0b");
        std::size_t used = 0;
        const unsigned long v = std::stoul(bin ? n->value.substr(2) : n->value, &used, bin ? 2 : 10);
        if (used != n->value.size() - (bin ? 2 : 0) || v > 127) fail("label must be 0-127");
      } catch (const std::logic_error&) {
        fail("label must be a number 0-127");
      }
    }
    return n;
  }

  std::vector<Token> t_;
  std::size_t i_ = 0;
};

std::uint32_t columns_of(const Query::Node& n) {
  switch (n.kind) {
    case Query::Node::kAnd:
    case Query::Node::kOr: return columns_of(*n.a) | columns_of(*n.b);
    case Query::Node::kNot: return columns_of(*n.a);
    case Query::Node::kHas: return kColPresence;
    case Query::Node::kLabelBit: return kColLabel7;
    case Query::Node::kCompare:
      if (n.key == "group") return kColActionGroup;
      if (n.key == "object") return kColObjectCategory;
      if (n.key == "split") return kColSplit;
      if (n.key == "status") return kColStatus;
      return kColLabel7;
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
  auto need = [&](std::size_t have, const char* what) {
    if (have != rows) throw QueryError(std::string("index column ") + what + " was not loaded");
  };
  switch (n.kind) {
    case Query::Node::kAnd:
    case Query::Node::kOr: {
      std::vector<std::uint8_t> b;
      eval(*n.a, t, out);
      eval(*n.b, t, b);
      if (n.kind == Query::Node::kAnd)
        for (std::size_t i = 0; i < rows; ++i) out[i] &= b[i];
      else
        for (std::size_t i = 0; i < rows; ++i) out[i] |= b[i];
      return;
    }
    case Query::Node::kNot:
      eval(*n.a, t, out);
      for (auto& v : out) v ^= 1;
      return;
    case Query::Node::kHas: {
      need(t.presence.size(), "presence");
      int bit = -1;
      for (std::size_t i = 0; i < t.component_names.size(); ++i)
        if (t.component_names[i] == n.value) bit = static_cast<int>(i);
      if (bit < 0) throw QueryError("has: unknown component '" + n.value + "'");
      const std::uint64_t m = std::uint64_t{1} << bit;
      fill_mask(out, t.presence, [m](std::uint64_t p) { return (p & m) != 0; });
      return;
    }
    case Query::Node::kLabelBit: {
      need(t.label7.size(), "label7");
      const std::uint8_t m = static_cast<std::uint8_t>(1u << (n.value[0] - '0'));
      fill_mask(out, t.label7, [m](std::uint8_t l) { return (l & m) != 0; });
      return;
    }
    case Query::Node::kCompare: break;
  }
  const bool neg = n.negate;
  auto coded = [&](const std::vector<std::int32_t>& col, const std::vector<std::string>& names) {
    std::int32_t code = -2;  // matches nothing
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n.value) code = static_cast<std::int32_t>(i);
    fill_mask(out, col, [code, neg](std::int32_t c) { return (c == code) != neg; });
  };
  if (n.key == "group") {
    need(t.action_group.size(), "action_group");
    coded(t.action_group, t.action_group_names);
  } else if (n.key == "object") {
    need(t.object_category.size(), "object_category");
    coded(t.object_category, t.object_category_names);
  } else if (n.key == "split") {
    need(t.split.size(), "split");
    std::uint8_t v = 0;
    parse_split(n.value, &v);
    fill_mask(out, t.split, [v, neg](std::uint8_t s) { return (s == v) != neg; });
  } else if (n.key == "status") {
    need(t.status.size(), "status");
    const std::uint8_t v = n.value == "failed" ? 1 : 0;
    fill_mask(out, t.status, [v, neg](std::uint8_t s) { return (s == v) != neg; });
  } else {
    need(t.label7.size(), "label7");
    const bool bin = n.value.starts_with("0b");
    const auto v = static_cast<std::uint8_t>(std::stoul(bin ? n.value.substr(2) : n.value, nullptr,
                                                        bin ? 2 : 10));
    fill_mask(out, t.label7, [v, neg](std::uint8_t l) { return (l == v) != neg; });
  }
}

}  // namespace

Query::Query(const std::string& expression) : root_(Parser(expression).parse()) {}
Query::~Query() = default;
Query::Query(Query&&) noexcept = default;

std::uint32_t Query::columns() const { return columns_of(*root_); }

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
