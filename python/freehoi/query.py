"""The index of a store as numpy columns, and the query language of `freehoi query --where`
(engine/query.hpp), evaluated column-wise with numpy:

    expr   := term { "or" term }          term := factor { "and" factor }
    factor := "not" factor | "(" expr ")" | test
    test   := "has:" COMPONENT | KEY ":" BIT | KEY ("=" | "==" | "!=") VALUE
    VALUE  := a word or a "double-quoted string"

Words are ASCII letters, digits and _:-. plus any non-ASCII character. At most MAX_DEPTH "("
and "not" may be open at once (a chain of `or` / `and` costs no depth), as in the C++ parser
(kMaxQueryDepth): deeper is a QueryError, never a RecursionError.

Keys: status (ok | failed), review (none | accepted | rejected: the verdicts of `freehoi
review`, read from STORE/reviews/review-*.h5, a later decision overriding an earlier one) and
the index columns, by the product catalog's short keys
(group, object, label, split: components/catalog.cpp) or by their column names.
"""
import h5py
import numpy as np

# The product catalog's index columns (components/catalog.cpp): query key -> (column, bits).
KEYS = {"group": "action_group", "object": "object_category", "label": "label7", "split": "split"}
BITS = {"label7": 7}


MAX_DEPTH = 100  # engine/query.hpp's kMaxQueryDepth


class QueryError(ValueError):
    pass


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


REVIEW_VERDICTS = ("none", "accepted", "rejected")


def load_reviews(store_dirs):
    """{entity id: (verdict name, note)} from the stores' review shards (engine/store/
    review_shards.hpp): files in number order, rows in order, the last decision wins."""
    import glob
    import os
    out = {}
    for d in store_dirs:
        for path in sorted(glob.glob(os.path.join(d, "reviews", "review-[0-9]*.h5"))):
            with h5py.File(path, "r") as f:
                if _text(f.attrs.get("freehoi_format", "")) != "freehoi-review-shard":
                    raise QueryError(f"{path}: not a freehoi review shard")
                for i, v, n in zip(f["entity_id"][()], f["verdict"][()], f["note"][()]):
                    out[int(i)] = (REVIEW_VERDICTS[int(v)], _text(n))
    return out


def load_index(shard_paths):
    """Concatenated index of the shards (see Store.index()), and each declared column's kind
    ("name", "enum" or "bits")."""
    cols = {"entity_id": [], "status": [], "source_key": []}
    kinds, has = {}, {}
    n_total = 0
    per_shard = []
    for path in shard_paths:
        with h5py.File(path, "r") as f:
            ix = f["index"]
            n = ix["entity_id"].shape[0]
            cols["entity_id"].append(ix["entity_id"][()].astype(np.uint64))
            cols["status"].append(ix["status"][()])
            sk = ix["source_key"]
            v, o = sk["values"][()], sk["offsets"][()]
            cols["source_key"] += [v[o[i]:o[i + 1]].tobytes().decode() for i in range(n)]
            names = [_text(c) for c in ix.attrs["component_names"]]
            presence = ix["presence"][()]
            shard = {"n": n, "presence": presence, "names": names, "columns": {}}
            for c in [_text(c) for c in ix.attrs.get("index_columns", [])]:
                if c + "_names" in ix:  # a name column: int32 codes into a table
                    table = [_text(t) for t in ix[c + "_names"][()]]
                    codes = ix[c][()]
                    shard["columns"][c] = np.array([table[k] if k >= 0 else None for k in codes], dtype=object)
                    kinds[c] = "name"
                elif c + "_names" in ix.attrs:  # an enum column: uint8 codes, names in an attribute
                    table = [_text(t) for t in ix.attrs[c + "_names"]]
                    shard["columns"][c] = np.array([table[k] for k in ix[c][()]], dtype=object)
                    kinds[c] = "enum"
                else:  # a bit field
                    shard["columns"][c] = ix[c][()].astype(np.uint8)
                    kinds[c] = "bits"
            per_shard.append(shard)
            n_total += n
    out = {
        "entity_id": np.concatenate(cols["entity_id"]) if per_shard else np.zeros(0, np.uint64),
        "status": np.array(["failed" if s else "ok" for a in cols["status"] for s in a], dtype=object),
        "source_key": np.array(cols["source_key"], dtype=object),
    }
    for c, kind in kinds.items():
        parts = []
        for s in per_shard:
            if c in s["columns"]:
                parts.append(s["columns"][c])
            else:
                parts.append(np.zeros(s["n"], np.uint8) if kind == "bits" else np.array([None] * s["n"], dtype=object))
        out[c] = np.concatenate(parts) if parts else np.zeros(0)
    # Component presence, by name (a shard's bit order is its own component_names).
    all_names = sorted({nm for s in per_shard for nm in s["names"]})
    for nm in all_names:
        parts = []
        for s in per_shard:
            if nm in s["names"]:
                bit = np.uint64(1) << np.uint64(s["names"].index(nm))
                parts.append((s["presence"] & bit) != 0)
            else:
                parts.append(np.zeros(s["n"], bool))
        has[nm] = np.concatenate(parts)
    out["has"] = has
    return out, kinds


def _tokens(s):
    out, i = [], 0
    word = lambda c: not c.isascii() or c.isalnum() or c in "_:-."
    while i < len(s):
        c = s[i]
        if c.isspace():
            i += 1
        elif c in "()":
            out.append((c, c, i)); i += 1
        elif c == "=":
            out.append(("=", "=", i)); i += 2 if s[i:i + 2] == "==" else 1
        elif s[i:i + 2] == "!=":
            out.append(("!=", "!=", i)); i += 2
        elif c == '"':
            j = s.find('"', i + 1)
            if j < 0:
                raise QueryError(f"unterminated string at position {i}")
            out.append(("str", s[i + 1:j], i)); i = j + 1
        elif word(c):
            j = i
            while j < len(s) and word(s[j]):
                j += 1
            out.append(("word", s[i:j], i)); i = j
        else:
            raise QueryError(f"unexpected '{c}' at position {i}")
    out.append(("end", "", len(s)))
    return out


def _bits_value(v, bits):
    try:
        x = int(v[2:], 2) if v.startswith("0b") else int(v, 10)
    except ValueError:
        return None
    return x if 0 <= x < (1 << bits) else None


class Query:
    """Parsed against an index (its columns decide which keys exist); QueryError with the
    position of a problem."""

    def __init__(self, expression, kinds):
        """kinds: the index's declared columns and their kinds (load_index)."""
        self.t, self.i, self.kinds, self.depth = _tokens(expression), 0, kinds, 0
        self.root = self._expr()
        if self._peek()[0] != "end":
            self._fail(f"unexpected '{self._peek()[1]}'")

    def _peek(self):
        return self.t[self.i]

    def _take(self):
        self.i += 1
        return self.t[self.i - 1]

    def _fail(self, what, pos=None):
        raise QueryError(f"{what} at position {self._peek()[2] if pos is None else pos}")

    def _is(self, w):
        return self._peek()[0] == "word" and self._peek()[1] == w

    def _chain(self, op, sep, operand):
        """One n-ary node for `a sep b sep c`, or the single operand itself."""
        first = operand()
        if not self._is(sep):
            return first
        operands = [first]
        while self._is(sep):
            self._take()
            operands.append(operand())
        return (op, operands)

    def _expr(self):
        return self._chain("or", "or", self._term)

    def _term(self):
        return self._chain("and", "and", self._factor)

    def _column(self, key, pos):
        col = KEYS.get(key, key)
        if col not in self.kinds:
            keys = ", ".join(["status", "review"] + list(KEYS)) + ", has:COMPONENT"
            self._fail(f"unknown key '{key}' (keys: {keys})", pos)
        return col

    def _descend(self, pos):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self._fail(f"more than {MAX_DEPTH} nested '(' and 'not'", pos)

    def _factor(self):
        if self._is("not"):
            self._descend(self._take()[2])
            n = ("not", self._factor())
            self.depth -= 1
            return n
        if self._peek()[0] == "(":
            self._descend(self._take()[2])
            n = self._expr()
            if self._peek()[0] != ")":
                self._fail("expected ')'")
            self._take()
            self.depth -= 1
            return n
        if self._peek()[0] != "word":
            self._fail("expected a test")
        _, text, pos = self._take()
        if ":" in text:
            key, arg = text.split(":", 1)
            if key == "has":
                if not arg:
                    self._fail("has: needs a component name", pos)
                return ("has", arg)
            col = self._column(key, pos)
            if self.kinds[col] != "bits":
                self._fail(f"'{key}:' needs a bit-field key", pos)
            bits = BITS.get(col, 8)
            if len(arg) != 1 or not arg.isdigit() or int(arg) >= bits:
                self._fail(f"{key}: needs a bit number 0-{bits - 1}", pos)
            return ("bit", col, int(arg))
        col = None if text in ("status", "review") else self._column(text, pos)
        if self._peek()[0] not in ("=", "!="):
            self._fail("expected = or !=")
        neg = self._take()[0] == "!="
        if self._peek()[0] not in ("word", "str"):
            self._fail("expected a value")
        value = self._take()[1]
        if text == "review":
            if value not in REVIEW_VERDICTS:
                self._fail("review must be none, accepted or rejected")
            return ("eq", "review", value, neg)
        if col is None:
            if value not in ("ok", "failed"):
                self._fail("status must be ok or failed")
            return ("eq", "status", value, neg)
        if self.kinds[col] == "bits":
            v = _bits_value(value, BITS.get(col, 8))
            if v is None:
                self._fail(f"{text} must be a number 0-{(1 << BITS.get(col, 8)) - 1}")
            return ("eq", col, v, neg)
        return ("eq", col, value, neg)

    def evaluate(self, index):
        """A boolean mask over the index rows."""
        return self._eval(self.root, index)

    def _eval(self, n, ix):
        rows = len(ix["entity_id"])
        op = n[0]
        if op in ("or", "and"):
            out = self._eval(n[1][0], ix)
            for o in n[1][1:]:
                out = (out | self._eval(o, ix)) if op == "or" else (out & self._eval(o, ix))
            return out
        if op == "not":
            return ~self._eval(n[1], ix)
        if op == "has":
            return ix["has"].get(n[1], np.zeros(rows, bool)).copy()
        if op == "bit":
            return (ix[n[1]] & np.uint8(1 << n[2])) != 0
        _, col, value, neg = n
        m = np.array([x == value for x in ix[col]], dtype=bool) if rows else np.zeros(0, bool)
        return ~m if neg else m
