// A component as JSON, field by field (used by `freehoi show` and by the tests that compare a
// store with what h5py reads). Fixed fields become numbers or nested arrays of their shape,
// ragged fields arrays of rows, strings strings.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/field.hpp"

namespace freehoi {

struct JsonWriter {
  nlohmann::json* out;
  template <class T>
  void operator()(const char* name, const T& value, const char*) {
    using Tr = FieldTraits<T>;
    using S = typename Tr::Scalar;
    auto scalar = [](S v) -> nlohmann::json {
      if constexpr (std::is_floating_point_v<S>) return static_cast<double>(v);
      else return v;
    };
    nlohmann::json j;
    if constexpr (Tr::kind == FieldKind::kFixed) {
      const auto shape = Tr::shape();
      const S* d = Tr::data(value);
      if (shape.empty()) {
        j = scalar(*d);
      } else if (shape.size() == 1) {
        j = nlohmann::json::array();
        for (std::int64_t i = 0; i < shape[0]; ++i) j.push_back(scalar(d[i]));
      } else {
        j = nlohmann::json::array();
        for (std::int64_t r = 0; r < shape[0]; ++r) {
          nlohmann::json row = nlohmann::json::array();
          for (std::int64_t c = 0; c < shape[1]; ++c) row.push_back(scalar(d[r * shape[1] + c]));
          j.push_back(row);
        }
      }
    } else if constexpr (Tr::kind == FieldKind::kRagged) {
      j = nlohmann::json::array();
      const S* d = Tr::data(value);
      const std::size_t rows = Tr::rows(value);
      for (std::size_t r = 0; r < rows; ++r) {
        if constexpr (Tr::kCols == 0) {
          j.push_back(scalar(d[r]));
        } else {
          nlohmann::json row = nlohmann::json::array();
          for (std::int64_t c = 0; c < Tr::kCols; ++c) row.push_back(scalar(d[r * Tr::kCols + c]));
          j.push_back(row);
        }
      }
    } else {
      j = value;
    }
    (*out)[name] = std::move(j);
  }
};

template <class C>
nlohmann::json component_to_json(const C& c) {
  nlohmann::json j = nlohmann::json::object();
  JsonWriter w{&j};
  C::visit(c, w);
  return j;
}

}  // namespace freehoi
