// How a C++ member of a component maps onto store fields.
//
// A component lists its members once, in a `visit` function:
//
//   template <class Self, class V> static void visit(Self& self, V& v) {
//     v("vertices", self.vertices, "m");
//     v("faces", self.faces, "");
//   }
//
// and the same list yields its schema, its writer and its reader. The member's C++ type picks
// the field kind:
//   Fixed      scalar, std::array<S, N>, fixed-size Eigen matrix -> dataset (rows, ...shape)
//   Ragged     std::vector<S>, Eigen (Dynamic x C, RowMajor)      -> values (sum, C) + offsets
//   String     std::string                                        -> ragged uint8 (UTF-8)
//   StringList std::vector<std::string>                           -> ragged strings of strings
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace freehoi {

enum class DType : std::uint8_t { kU8, kI32, kU32, kI64, kU64, kF32, kF64 };
enum class FieldKind : std::uint8_t { kFixed, kRagged, kString, kStringList };

const char* dtype_name(DType d);
std::size_t dtype_size(DType d);
const char* field_kind_name(FieldKind k);

template <class S>
constexpr DType dtype_of() {
  if constexpr (std::is_same_v<S, std::uint8_t> || std::is_same_v<S, bool>) return DType::kU8;
  else if constexpr (std::is_same_v<S, std::int32_t>) return DType::kI32;
  else if constexpr (std::is_same_v<S, std::uint32_t>) return DType::kU32;
  else if constexpr (std::is_same_v<S, std::int64_t>) return DType::kI64;
  else if constexpr (std::is_same_v<S, std::uint64_t>) return DType::kU64;
  else if constexpr (std::is_same_v<S, float>) return DType::kF32;
  else if constexpr (std::is_same_v<S, double>) return DType::kF64;
  else static_assert(sizeof(S) == 0, "unsupported scalar type in a component field");
}

// Common matrix shapes. Row-major so that memory order equals the (rows, cols) order h5py and
// numpy see.
using PointsXf = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // (N, 3)
using PointsXd = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // (N, 3), computation only
using FacesXi = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;  // (F, 3)
using ColorsXu8 = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;  // (N, 3)
using Mat3f = Eigen::Matrix<float, 3, 3, Eigen::RowMajor>;
using Mat23f = Eigen::Matrix<float, 2, 3, Eigen::RowMajor>;
using Vec3f = Eigen::Matrix<float, 3, 1>;
using Joints21f = Eigen::Matrix<float, 21, 3, Eigen::RowMajor>;

template <class T>
struct FieldTraits;  // specialised below; a missing one is a compile error

template <class S>
  requires std::is_arithmetic_v<S>
struct FieldTraits<S> {
  static constexpr FieldKind kind = FieldKind::kFixed;
  using Scalar = S;
  static std::vector<std::int64_t> shape() { return {}; }
  static const S* data(const S& v) { return &v; }
  static S* data(S& v) { return &v; }
};

template <class S, std::size_t N>
struct FieldTraits<std::array<S, N>> {
  static constexpr FieldKind kind = FieldKind::kFixed;
  using Scalar = S;
  static std::vector<std::int64_t> shape() { return {static_cast<std::int64_t>(N)}; }
  static const S* data(const std::array<S, N>& v) { return v.data(); }
  static S* data(std::array<S, N>& v) { return v.data(); }
};

// Fixed-size Eigen matrices must be row-major (or vectors) so data() is in (rows, cols) order.
template <class S, int R, int C, int O>
  requires(R > 0 && C > 0 && (C == 1 || (O & Eigen::RowMajor) != 0))
struct FieldTraits<Eigen::Matrix<S, R, C, O>> {
  static constexpr FieldKind kind = FieldKind::kFixed;
  using Scalar = S;
  static std::vector<std::int64_t> shape() {
    if constexpr (C == 1) return {R};
    else return {R, C};
  }
  static const S* data(const Eigen::Matrix<S, R, C, O>& v) { return v.data(); }
  static S* data(Eigen::Matrix<S, R, C, O>& v) { return v.data(); }
};

template <class S>
  requires std::is_arithmetic_v<S>
struct FieldTraits<std::vector<S>> {
  static constexpr FieldKind kind = FieldKind::kRagged;
  using Scalar = S;
  static constexpr std::int64_t kCols = 0;  // 1-D values
  static std::vector<std::int64_t> shape() { return {-1}; }
  static std::size_t rows(const std::vector<S>& v) { return v.size(); }
  static const S* data(const std::vector<S>& v) { return v.data(); }
  static S* resize(std::vector<S>& v, std::size_t rows) {
    v.resize(rows);
    return v.data();
  }
};

template <class S, int C>
  requires(C > 0)
struct FieldTraits<Eigen::Matrix<S, Eigen::Dynamic, C, Eigen::RowMajor>> {
  using M = Eigen::Matrix<S, Eigen::Dynamic, C, Eigen::RowMajor>;
  static constexpr FieldKind kind = FieldKind::kRagged;
  using Scalar = S;
  static constexpr std::int64_t kCols = C;
  static std::vector<std::int64_t> shape() { return {-1, C}; }
  static std::size_t rows(const M& v) { return static_cast<std::size_t>(v.rows()); }
  static const S* data(const M& v) { return v.data(); }
  static S* resize(M& v, std::size_t rows) {
    v.resize(static_cast<Eigen::Index>(rows), C);
    return v.data();
  }
};

template <>
struct FieldTraits<std::string> {
  static constexpr FieldKind kind = FieldKind::kString;
  using Scalar = std::uint8_t;
  static std::vector<std::int64_t> shape() { return {-1}; }
};

template <>
struct FieldTraits<std::vector<std::string>> {
  static constexpr FieldKind kind = FieldKind::kStringList;
  using Scalar = std::uint8_t;
  static std::vector<std::int64_t> shape() { return {-1, -1}; }
};

}  // namespace freehoi
