#include "engine/test_catalog.hpp"

#include "engine/catalog_entries.hpp"

namespace freehoi::test {

const ComponentCatalog& test_catalog() {
  static const ComponentCatalog catalog(
      catalog_entries<SourceFile, Meta, Cloud, Labels, Notes, Pose, Tier, Failure, Provenance>(),
      {
          {.name = "action_group",
           .key = "group",
           .kind = IndexColumn::Kind::kName,
           .name_of = [](const ComponentAccess& e) -> std::string {
             const auto* m = e.find<Meta>();
             return m ? m->group : "";
           }},
          {.name = "object_category",
           .key = "object",
           .kind = IndexColumn::Kind::kName,
           .name_of = [](const ComponentAccess& e) -> std::string {
             if (const auto* m = e.find<Meta>(); m && !m->object.empty()) return m->object;
             const auto* s = e.find<SourceFile>();
             return s ? s->category : "";
           }},
          {.name = "label7",
           .key = "label",
           .kind = IndexColumn::Kind::kBits,
           .bits = 7,
           .code_of = [](const ComponentAccess& e) -> std::uint8_t {
             const auto* l = e.find<Labels>();
             return l ? l->label7 : 0;
           }},
          {.name = "split",
           .key = "split",
           .kind = IndexColumn::Kind::kEnum,
           .values = {"none", "train", "val", "test"},
           .code_of = [](const ComponentAccess& e) -> std::uint8_t {
             const auto* t = e.find<Tier>();
             return t ? t->split : 0;
           }},
      });
  return catalog;
}

void fill_test_entity(EntityRecord& e, std::uint64_t seed) {
  const float s = static_cast<float>(seed % 1000) * 0.001f;
  const int n = static_cast<int>(seed % 7);  // 0 .. 6 rows, so some rows are empty
  e.emplace(SourceFile{"key/" + std::to_string(seed), "/data/" + std::to_string(seed) + ".obj",
                       seed % 2 ? "bottle" : "bunny"});
  Meta m;
  m.group = seed % 3 ? "push" : "grasp";
  m.object = seed % 2 ? "bottle" : "cup";
  m.label = "Pushing a cup \xc3\xa9 from left to right";  // UTF-8
  m.frames = static_cast<std::int32_t>(40 + seed);
  m.fps = 12.f;
  e.emplace(m);
  Cloud c;
  c.points.setConstant(n, 3, s);
  c.normals.setConstant(n, 3, -s);
  c.scale_m = 0.1f + s;
  c.centre_m << s, 2 * s, 3 * s;
  e.emplace(c);
  Labels l;
  l.parts[seed % 17] = 1;
  l.label7 = static_cast<std::uint8_t>(seed % 128);
  e.emplace(l);
  Notes notes;
  for (int i = 0; i < n; ++i) notes.words.push_back(i % 2 ? "index pad" : "");
  notes.bytes.assign(static_cast<std::size_t>(n * 3), static_cast<std::uint8_t>(seed));
  for (int i = 0; i < n; ++i) notes.values.push_back(1.f - i * 0.1f);
  e.emplace(notes);
  Pose p;
  p.R(0, 1) = s;
  p.A << 1, s, 2, -s, 1, 3;
  p.xy = {s, -s};
  p.t = 1700000000 + static_cast<std::int64_t>(seed);
  p.u = ~seed;
  e.emplace(p);
  e.emplace(Tier{static_cast<std::uint8_t>(seed % 4)});
  if (seed % 5 == 0)
    e.emplace(Failure{"make_cloud", "Cloud", "bad cloud " + std::to_string(seed), "test",
                      "{\"seed\":" + std::to_string(seed) + "}"});
  Provenance pr;
  pr.systems = {"make_meta", "make_cloud"};
  pr.versions = {"1", "1"};
  pr.params_hash = {seed, ~seed};
  pr.params = {"{}", "{\"n\":3}"};
  pr.time_unix_s = 1700000000 + static_cast<std::int64_t>(seed);
  e.emplace(pr);
}

}  // namespace freehoi::test
