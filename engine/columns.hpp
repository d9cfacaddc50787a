// Column buffers: the in-memory form of one shard's component data before it goes to HDF5, and
// the visitors that move a component's members in and out of it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/field.hpp"

namespace freehoi {

// One field of one component over the rows (entities) of a shard.
//   Fixed:      data holds rows * row_bytes.
//   Ragged:     data holds all values; offsets[r]..offsets[r+1] are row r's value rows.
//   String:     data holds UTF-8 bytes; offsets as Ragged (in bytes).
//   StringList: data holds bytes; item_offsets[i]..[i+1] is string i (bytes);
//               offsets[r]..offsets[r+1] are row r's strings (indices into item_offsets).
struct FieldColumn {
  std::vector<std::byte> data;
  std::vector<std::uint64_t> offsets{0};
  std::vector<std::uint64_t> item_offsets{0};
  std::size_t bytes() const {
    return data.size() + 8 * (offsets.size() + item_offsets.size());
  }
};

// One field's value for one row, as read back from a store.
struct FieldData {
  std::vector<std::byte> data;
  std::uint64_t rows = 0;                   // Ragged/String: value rows; StringList: strings
  std::vector<std::uint64_t> item_offsets;  // StringList only: rows + 1 byte offsets
};

inline void append_bytes(std::vector<std::byte>& out, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::byte*>(p);
  out.insert(out.end(), b, b + n);
}

// Appends one component's members to the shard's columns (one FieldColumn per field, in
// visit order).
struct ColumnPacker {
  std::vector<FieldColumn>* columns;
  std::size_t i = 0;
  template <class T>
  void operator()(const char*, const T& value, const char*) {
    using Tr = FieldTraits<T>;
    FieldColumn& col = (*columns)[i++];
    if constexpr (Tr::kind == FieldKind::kFixed) {
      std::size_t n = 1;
      for (auto d : Tr::shape()) n *= static_cast<std::size_t>(d);
      append_bytes(col.data, Tr::data(value), n * sizeof(typename Tr::Scalar));
    } else if constexpr (Tr::kind == FieldKind::kRagged) {
      const std::size_t rows = Tr::rows(value);
      const std::size_t cols = Tr::kCols == 0 ? 1 : Tr::kCols;
      append_bytes(col.data, Tr::data(value), rows * cols * sizeof(typename Tr::Scalar));
      col.offsets.push_back(col.offsets.back() + rows);
    } else if constexpr (Tr::kind == FieldKind::kString) {
      append_bytes(col.data, value.data(), value.size());
      col.offsets.push_back(col.offsets.back() + value.size());
    } else {
      for (const std::string& s : value) {
        append_bytes(col.data, s.data(), s.size());
        col.item_offsets.push_back(col.item_offsets.back() + s.size());
      }
      col.offsets.push_back(col.offsets.back() + value.size());
    }
  }
};

// Fills a component's members from one row's FieldData (one per field, in visit order).
// Sizes were validated by the reader against the schema; this checks them again because a
// corrupt file must never turn into an out-of-bounds copy.
struct ColumnUnpacker {
  std::vector<FieldData>* fields;
  std::size_t i = 0;
  template <class T>
  void operator()(const char* name, T& value, const char*) {
    using Tr = FieldTraits<T>;
    FieldData& f = (*fields)[i++];
    auto check = [&](std::size_t want) {
      if (f.data.size() != want)
        throw std::runtime_error(std::string("field '") + name + "': " +
                                 std::to_string(f.data.size()) + " bytes, expected " +
                                 std::to_string(want));
    };
    if constexpr (Tr::kind == FieldKind::kFixed) {
      std::size_t n = 1;
      for (auto d : Tr::shape()) n *= static_cast<std::size_t>(d);
      check(n * sizeof(typename Tr::Scalar));
      std::memcpy(Tr::data(value), f.data.data(), f.data.size());
    } else if constexpr (Tr::kind == FieldKind::kRagged) {
      const std::size_t cols = Tr::kCols == 0 ? 1 : Tr::kCols;
      check(f.rows * cols * sizeof(typename Tr::Scalar));
      typename Tr::Scalar* dst = Tr::resize(value, f.rows);
      if (!f.data.empty()) std::memcpy(dst, f.data.data(), f.data.size());
    } else if constexpr (Tr::kind == FieldKind::kString) {
      value.assign(reinterpret_cast<const char*>(f.data.data()), f.data.size());
    } else {
      if (f.item_offsets.size() != f.rows + 1 || f.item_offsets.back() > f.data.size())
        throw std::runtime_error(std::string("field '") + name + "': bad string offsets");
      value.resize(f.rows);
      for (std::size_t k = 0; k < f.rows; ++k) {
        if (f.item_offsets[k] > f.item_offsets[k + 1])
          throw std::runtime_error(std::string("field '") + name + "': bad string offsets");
        value[k].assign(reinterpret_cast<const char*>(f.data.data()) + f.item_offsets[k],
                        f.item_offsets[k + 1] - f.item_offsets[k]);
      }
    }
  }
};

}  // namespace freehoi
