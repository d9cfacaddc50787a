#include "engine/field.hpp"

namespace freehoi {

const char* dtype_name(DType d) {
  switch (d) {
    case DType::kU8: return "uint8";
    case DType::kI32: return "int32";
    case DType::kU32: return "uint32";
    case DType::kI64: return "int64";
    case DType::kU64: return "uint64";
    case DType::kF32: return "float32";
    case DType::kF64: return "float64";
  }
  return "?";
}

std::size_t dtype_size(DType d) {
  switch (d) {
    case DType::kU8: return 1;
    case DType::kI32: case DType::kU32: case DType::kF32: return 4;
    case DType::kI64: case DType::kU64: case DType::kF64: return 8;
  }
  return 1;
}

const char* field_kind_name(FieldKind k) {
  switch (k) {
    case FieldKind::kFixed: return "fixed";
    case FieldKind::kRagged: return "ragged";
    case FieldKind::kString: return "string";
    case FieldKind::kStringList: return "string_list";
  }
  return "?";
}

}  // namespace freehoi
