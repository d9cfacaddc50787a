// Component schemas: what the store records about each component so that a reader (freehoi or
// h5py) knows every field's kind, dtype, shape and unit, and so that a file written by another
// schema version is refused with a clear message instead of being misread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/field.hpp"

namespace freehoi {

struct FieldSchema {
  std::string name;
  FieldKind kind = FieldKind::kFixed;
  DType dtype = DType::kF32;
  // Per-row shape. Fixed: the full per-row shape ({} for a scalar). Ragged: {-1} or {-1, C}
  // where -1 is the variable row count. String: {-1} bytes. StringList: {-1, -1}.
  std::vector<std::int64_t> shape;
  std::string unit;  // "m", "rad", "px", "" for unitless; written as the dataset's "units" attr
};

struct ComponentSchema {
  std::string name;
  int version = 1;
  // The oldest schema version a store may hold and still be read (C::kOldestVersion, else
  // C::kVersion). A newer version may only add fields to an older one: a file of an older
  // version reads with the fields it lacks at their defaults (a default-constructed
  // component's values).
  int oldest_version = 1;
  std::vector<FieldSchema> fields;

  // JSON text stored as the component group's "schema" attribute.
  std::string to_json() const;
};

// Builds the schema by visiting a default-constructed component.
struct SchemaBuilder {
  std::vector<FieldSchema>* fields;
  template <class T>
  void operator()(const char* name, const T&, const char* unit) {
    using Tr = FieldTraits<T>;
    fields->push_back(
        FieldSchema{name, Tr::kind, dtype_of<typename Tr::Scalar>(), Tr::shape(), unit});
  }
};

template <class C>
ComponentSchema schema_of() {
  ComponentSchema s;
  s.name = C::kName;
  s.version = C::kVersion;
  if constexpr (requires { C::kOldestVersion; })
    s.oldest_version = C::kOldestVersion;
  else
    s.oldest_version = C::kVersion;
  C probe{};
  SchemaBuilder b{&s.fields};
  C::visit(probe, b);
  return s;
}

}  // namespace freehoi
