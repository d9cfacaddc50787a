// A small product for the engine's tests: components that cover every field kind and index
// columns of every kind, so the store, the query language and the scheduler are tested
// without any of freehoi's real components.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/catalog.hpp"
#include "engine/entity_record.hpp"
#include "engine/failure.hpp"
#include "engine/field.hpp"
#include "engine/provenance.hpp"
#include "engine/source_file.hpp"

namespace freehoi::test {

struct Meta {  // strings and scalars; fills the group and object columns
  static constexpr const char* kName = "Meta";
  static constexpr int kVersion = 1;
  std::string group, object, label;
  std::int32_t frames = 0;
  float fps = 0;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("group", s.group, "");
    v("object", s.object, "");
    v("label", s.label, "");
    v("frames", s.frames, "frames");
    v("fps", s.fps, "1/s");
  }
};

struct Cloud {  // ragged Eigen rows and fixed vectors
  static constexpr const char* kName = "Cloud";
  static constexpr int kVersion = 1;
  PointsXf points, normals;
  float scale_m = 0;
  Vec3f centre_m = Vec3f::Zero();
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("points", s.points, "m");
    v("normals", s.normals, "");
    v("scale", s.scale_m, "m");
    v("centre", s.centre_m, "m");
  }
};

struct Labels {  // fixed arrays; fills the label column
  static constexpr const char* kName = "Labels";
  static constexpr int kVersion = 1;
  std::array<std::uint8_t, 17> parts{};
  std::uint8_t label7 = 0;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("parts", s.parts, "bool");
    v("label7", s.label7, "bits");
  }
};

struct Notes {  // string lists and 1-D ragged values
  static constexpr const char* kName = "Notes";
  static constexpr int kVersion = 1;
  std::vector<std::string> words;
  std::vector<std::uint8_t> bytes;
  std::vector<float> values;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("words", s.words, "");
    v("bytes", s.bytes, "png");
    v("values", s.values, "");
  }
};

struct Pose {  // fixed matrices and 64-bit scalars
  static constexpr const char* kName = "Pose";
  static constexpr int kVersion = 1;
  Mat3f R = Mat3f::Identity();
  Mat23f A = Mat23f::Zero();
  std::array<double, 2> xy{};
  std::int64_t t = 0;
  std::uint64_t u = 0;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("R", s.R, "");
    v("A", s.A, "px");
    v("xy", s.xy, "m");
    v("t", s.t, "s");
    v("u", s.u, "");
  }
};

struct Tier {  // fills the split column
  static constexpr const char* kName = "Tier";
  static constexpr int kVersion = 1;
  std::uint8_t split = 0;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("split", s.split, "0=none,1=train,2=val,3=test");
  }
};

// SourceFile, Meta, Cloud, Labels, Notes, Pose, Tier, Failure, Provenance; index columns
// action_group (key group, name), object_category (key object, name), label7 (key label, 7
// bits), split (enum none/train/val/test).
const ComponentCatalog& test_catalog();

// Gives `e` every test component, with sizes and values that depend on `seed` (so entities
// differ) and cover every field kind: empty and non-empty ragged rows, strings with non-ASCII
// bytes, string lists with empty strings; every fifth entity has a Failure.
void fill_test_entity(EntityRecord& e, std::uint64_t seed);

}  // namespace freehoi::test
