#include "systems/touch/touch_data.hpp"

#include <algorithm>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "components/captions.hpp"
#include "components/catalog.hpp"
#include "components/contact_maps.hpp"
#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/part_contacts.hpp"
#include "components/split.hpp"
#include "engine/entity_record.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/data/feature_file.hpp"
#include "systems/hand/hand_parts.hpp"

namespace freehoi {
std::string dsc_text(const Captions& c) {
  std::string s = c.dsc_general;
  for (const std::string* part : {&c.dsc_physical, &c.dsc_obj_contact})
    if (!part->empty()) s += (s.empty() ? "" : " ") + *part;
  for (const auto& h : c.dsc_hand_contact) s += (s.empty() ? "" : " ") + h;
  return s;
}

std::array<bool, 17> hand_parts_named(const std::vector<std::string>& names) {
  std::array<bool, kHandParts> named{};
  for (const auto& name : names)
    for (int p = 0; p < kHandParts; ++p)
      if (name == kHandPartNames[static_cast<std::size_t>(p)])
        named[static_cast<std::size_t>(p)] = true;
  return named;
}

OutsideText attach_text_features(TouchData& data, const std::string& path) {
  const FeatureSequences ssc_file = read_feature_sequences(path, "ssc"),
                         dsc_file = read_feature_sequences(path, "dsc");
  const FeatureTable &ssc = ssc_file.rows, &dsc = dsc_file.rows;
  if (ssc.empty() || dsc.empty())
    throw std::runtime_error("features file " + path + ": the ssc and dsc groups need rows");
  if (ssc_file.dim != dsc_file.dim || ssc_file.tokens != dsc_file.tokens)
    throw std::runtime_error("features file " + path + ": ssc has " + std::to_string(ssc_file.dim) +
                             (ssc_file.tokens ? "-d token" : "-d") + " features, dsc " +
                             std::to_string(dsc_file.dim) + (dsc_file.tokens ? "-d token" : "-d"));
  std::vector<TouchSample> kept;
  for (TouchSample& s : data.samples) {
    const auto a = ssc.find(s.id), b = dsc.find(s.id);
    if (a == ssc.end() || b == dsc.end()) {
      data.skipped.push_back(
          {s.id, s.key, "TextFeatures",
           std::string("no ") + (a == ssc.end() ? "ssc" : "dsc") + " features in " + path});
      continue;
    }
    s.ssc_features.assign(a->second.data(), a->second.data() + a->second.size());
    s.dsc_features.assign(b->second.data(), b->second.data() + b->second.size());
    kept.push_back(std::move(s));
  }
  data.samples = std::move(kept);
  return {ssc_file.dim, ssc_file.tokens};
}

namespace {

// Samples of one object (synth-hoi's, or several generations of a store) carry the same mesh:
// one copy is kept per distinct mesh.
class MeshPool {
 public:
  std::shared_ptr<const ObjectMesh> get(const ObjectMesh& mesh) {
    const std::string_view v(reinterpret_cast<const char*>(mesh.vertices.data()),
                             sizeof(float) * static_cast<std::size_t>(mesh.vertices.size()));
    const std::string_view f(reinterpret_cast<const char*>(mesh.faces.data()),
                             sizeof(int) * static_cast<std::size_t>(mesh.faces.size()));
    const std::size_t h =
        std::hash<std::string_view>{}(v) ^ (std::hash<std::string_view>{}(f) << 1);
    for (const auto& m : pool_[h])
      if (m->vertices.rows() == mesh.vertices.rows() && m->faces.rows() == mesh.faces.rows() &&
          m->vertices == mesh.vertices && m->faces == mesh.faces)
        return m;
    auto m = std::make_shared<const ObjectMesh>(mesh);
    pool_[h].push_back(m);
    return m;
  }

 private:
  std::unordered_map<std::size_t, std::vector<std::shared_ptr<const ObjectMesh>>> pool_;
};

}  // namespace

TouchData load_touch_samples(const std::string& store_dir, int object_points,
                             const std::vector<int>& hand_labels, std::uint8_t split,
                             bool with_meshes) {
  MeshPool meshes;
  StoreReader reader(store_dir, component_catalog());
  std::unordered_map<EntityId, std::string> keys;
  reader.for_each_index_row([&](EntityId id, const std::string& key) { keys[id] = key; });
  const std::size_t n_hand = hand_labels.size();
  TouchData data;
  for (EntityId id : reader.ids()) {
    EntityRecord rec(id);
    reader.read(id, rec);
    const std::string key = keys.count(id) ? keys[id] : "";
    auto skip = [&](const char* component, std::string what) {
      data.skipped.push_back({id, key, component, std::move(what)});
    };
    const auto* pts = rec.find<ObjectPoints>();
    const auto* mano = rec.find<ManoParams>();
    const auto* maps = rec.find<ContactMaps>();
    const auto* caps = rec.find<Captions>();
    if (!pts) {
      skip("ObjectPoints", "missing");
      continue;
    }
    if (!mano) {
      skip("ManoParams", "missing");
      continue;
    }
    if (!maps) {
      skip("ContactMaps", "missing");
      continue;
    }
    if (!caps) {
      skip("Captions", "missing");
      continue;
    }
    if (pts->points.rows() != object_points || pts->normals.rows() != object_points) {
      skip("ObjectPoints", "has " + std::to_string(pts->points.rows()) +
                               " points, the model needs " + std::to_string(object_points));
      continue;
    }
    if (!(pts->scale_m > 0)) {
      skip("ObjectPoints", "scale is not positive");
      continue;
    }
    if (maps->object.size() != static_cast<std::size_t>(object_points)) {
      skip("ContactMaps", "object map has " + std::to_string(maps->object.size()) + " values for " +
                              std::to_string(object_points) + " points");
      continue;
    }
    if (maps->hand.size() != n_hand) {
      skip("ContactMaps", "hand map has " + std::to_string(maps->hand.size()) +
                              " values, the hand model has " + std::to_string(n_hand) +
                              " vertices");
      continue;
    }
    const auto* mesh = rec.find<ObjectMesh>();
    if (with_meshes && (!mesh || mesh->faces.rows() == 0)) {
      skip("ObjectMesh", mesh ? "has no faces" : "missing (the refiner's physical losses need it)");
      continue;
    }
    const auto* split_c = rec.find<Split>();
    const std::uint8_t kind = split_c ? split_c->split : 1;
    if (split != 0 && kind != split) continue;

    TouchSample s;
    s.id = id;
    s.key = key;
    s.points.assign(pts->points.data(), pts->points.data() + 3 * object_points);
    s.normals.assign(pts->normals.data(), pts->normals.data() + 3 * object_points);
    s.scale_m = pts->scale_m;
    s.centre_m = {pts->centre_m.x(), pts->centre_m.y(), pts->centre_m.z()};
    s.object_contact = maps->object;
    s.hand_contact = maps->hand;
    std::copy(mano->beta.begin(), mano->beta.end(), s.hand.begin());
    std::copy(mano->hand_pose.begin(), mano->hand_pose.end(), s.hand.begin() + 10);
    std::copy(mano->global_rot.begin(), mano->global_rot.end(), s.hand.begin() + 55);
    std::copy(mano->transl.begin(), mano->transl.end(), s.hand.begin() + 58);
    s.ssc = caps->ssc;
    s.dsc = dsc_text(*caps);
    std::array<bool, kHandParts> named = hand_parts_named(caps->dsc_hand_contact);
    const bool any = std::find(named.begin(), named.end(), true) != named.end();
    if (!any)
      if (const auto* pc = rec.find<PartContacts>())
        for (int p = 0; p < kHandParts; ++p) named[p] = pc->parts[p] != 0;
    s.hand_part_mask.resize(n_hand);
    for (std::size_t v = 0; v < n_hand; ++v) s.hand_part_mask[v] = named[hand_labels[v]] ? 1 : 0;
    s.split = kind;
    if (with_meshes) s.mesh = meshes.get(*mesh);
    data.samples.push_back(std::move(s));
  }
  return data;
}

}  // namespace freehoi
