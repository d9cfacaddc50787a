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
#include "engine/registry.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_source.hpp"
#include "systems/data/feature_file.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/touch/text_hash.hpp"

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

namespace {

// The components a training sample is made of (ObjectMesh only in the index pass, for the
// refiner's meshes).
std::vector<std::string> sample_components(bool with_mesh) {
  std::vector<std::string> c = {ObjectPoints::kName, ManoParams::kName,   ContactMaps::kName,
                                Captions::kName,     PartContacts::kName, Split::kName};
  if (with_mesh) c.push_back(ObjectMesh::kName);
  return c;
}

enum class Verdict { kUsable, kUnusable, kOtherSplit };

// Checks one entity's record as a training sample and, when usable and `out` is given, fills
// it (all but mesh and text features). `problem` gets the component and what is wrong when
// unusable.
Verdict make_sample(const ComponentAccess& rec, int object_points, const std::vector<int>& labels,
                    std::uint8_t split, bool need_mesh, TouchSample* out,
                    TouchSampleProblem& problem) {
  auto unusable = [&](const char* component, std::string what) {
    problem.component = component;
    problem.what = std::move(what);
    return Verdict::kUnusable;
  };
  const std::size_t n_hand = labels.size();
  const auto* pts = rec.find<ObjectPoints>();
  const auto* mano = rec.find<ManoParams>();
  const auto* maps = rec.find<ContactMaps>();
  const auto* caps = rec.find<Captions>();
  if (!pts) return unusable("ObjectPoints", "missing");
  if (!mano) return unusable("ManoParams", "missing");
  if (!maps) return unusable("ContactMaps", "missing");
  if (!caps) return unusable("Captions", "missing");
  if (pts->points.rows() != object_points || pts->normals.rows() != object_points)
    return unusable("ObjectPoints", "has " + std::to_string(pts->points.rows()) +
                                        " points, the model needs " +
                                        std::to_string(object_points));
  if (!(pts->scale_m > 0)) return unusable("ObjectPoints", "scale is not positive");
  if (maps->object.size() != static_cast<std::size_t>(object_points))
    return unusable("ContactMaps", "object map has " + std::to_string(maps->object.size()) +
                                       " values for " + std::to_string(object_points) + " points");
  if (maps->hand.size() != n_hand)
    return unusable("ContactMaps", "hand map has " + std::to_string(maps->hand.size()) +
                                       " values, the hand model has " + std::to_string(n_hand) +
                                       " vertices");
  if (need_mesh) {
    const auto* mesh = rec.find<ObjectMesh>();
    if (!mesh || mesh->faces.rows() == 0)
      return unusable("ObjectMesh",
                      mesh ? "has no faces" : "missing (the refiner's physical losses need it)");
  }
  const auto* split_c = rec.find<Split>();
  const std::uint8_t kind = split_c ? split_c->split : 1;
  if (split != 0 && kind != split) return Verdict::kOtherSplit;
  if (!out) return Verdict::kUsable;

  TouchSample& s = *out;
  s.id = rec.id();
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
  for (std::size_t v = 0; v < n_hand; ++v) s.hand_part_mask[v] = named[labels[v]] ? 1 : 0;
  s.split = kind;
  return Verdict::kUsable;
}

}  // namespace

struct TouchSampleSource::Impl {
  Impl(const std::string& dir) : reader(dir, component_catalog()) {}
  StoreReader reader;
  int object_points = 0;
  std::vector<int> labels;
  std::uint8_t split = 0;
  bool outside_text = false;
  FeatureSequences ssc, dsc;  // from use_text_features: only the kept samples' rows
};

TouchSampleSource::TouchSampleSource(const std::string& store_dir, int object_points,
                                     std::vector<int> hand_labels, std::uint8_t split,
                                     bool with_meshes)
    : impl_(std::make_unique<Impl>(store_dir)) {
  impl_->object_points = object_points;
  impl_->labels = std::move(hand_labels);
  impl_->split = split;
  StoreReader& reader = impl_->reader;
  std::unordered_map<EntityId, std::string> keys;
  reader.for_each_index_row([&](EntityId id, const std::string& key) { keys[id] = key; });
  MeshPool meshes;
  const std::vector<std::string> only = sample_components(with_meshes);
  // In store order; the source lets go of each shard's chunk caches as it moves on.
  StoreSource pass(reader, only);
  EntityRecord rec;
  while (pass.next(rec)) {
    const EntityId id = rec.id();
    const auto k = keys.find(id);
    TouchSampleProblem problem{id, k == keys.end() ? "" : k->second, "", ""};
    const Verdict v =
        make_sample(rec, object_points, impl_->labels, split, with_meshes, nullptr, problem);
    if (v == Verdict::kUnusable) skipped_.push_back(std::move(problem));
    if (v != Verdict::kUsable) continue;
    const auto* caps = rec.find<Captions>();
    for (const std::string& text : {caps->ssc, dsc_text(*caps)})
      for (std::string& w : text_words(text)) words_.insert(std::move(w));
    position_[id] = entries_.size();
    const auto* split_of = rec.find<Split>();
    entries_.push_back({id, problem.key,
                        with_meshes ? meshes.get(*rec.find<ObjectMesh>()) : nullptr,
                        split_of ? static_cast<double>(split_of->sampling_weight) : 0.0});
  }
  reader.close_datasets();
}

TouchSampleSource::~TouchSampleSource() = default;

std::vector<std::shared_ptr<const ObjectMesh>> TouchSampleSource::meshes() const {
  std::vector<std::shared_ptr<const ObjectMesh>> out;
  for (const Entry& e : entries_)
    if (e.mesh && std::find(out.begin(), out.end(), e.mesh) == out.end()) out.push_back(e.mesh);
  return out;
}

OutsideText TouchSampleSource::use_text_features(const std::string& path) {
  FeatureSequences ssc = read_feature_sequences(path, "ssc"),
                   dsc = read_feature_sequences(path, "dsc");
  if (ssc.rows.empty() || dsc.rows.empty())
    throw std::runtime_error("features file " + path + ": the ssc and dsc groups need rows");
  if (ssc.dim != dsc.dim || ssc.tokens != dsc.tokens)
    throw std::runtime_error("features file " + path + ": ssc has " + std::to_string(ssc.dim) +
                             (ssc.tokens ? "-d token" : "-d") + " features, dsc " +
                             std::to_string(dsc.dim) + (dsc.tokens ? "-d token" : "-d"));
  std::vector<Entry> kept;
  FeatureSequences& ks = impl_->ssc;
  FeatureSequences& kd = impl_->dsc;
  ks = {ssc.dim, ssc.tokens, {}};
  kd = {dsc.dim, dsc.tokens, {}};
  for (Entry& e : entries_) {
    const auto a = ssc.rows.find(e.id), b = dsc.rows.find(e.id);
    if (a == ssc.rows.end() || b == dsc.rows.end()) {
      skipped_.push_back(
          {e.id, e.key, "TextFeatures",
           std::string("no ") + (a == ssc.rows.end() ? "ssc" : "dsc") + " features in " + path});
      continue;
    }
    ks.rows.emplace(e.id, std::move(a->second));
    kd.rows.emplace(e.id, std::move(b->second));
    kept.push_back(std::move(e));
  }
  entries_ = std::move(kept);
  position_.clear();
  for (std::size_t i = 0; i < entries_.size(); ++i) position_[entries_[i].id] = i;
  impl_->outside_text = true;
  return {ssc.dim, ssc.tokens};
}

std::vector<EntityId> TouchSampleSource::read(const std::vector<std::size_t>& positions,
                                              Registry& batch) {
  const std::vector<std::string> only = sample_components(false);
  std::vector<EntityId> ids;
  ids.reserve(positions.size());
  for (std::size_t i : positions) {
    const EntityId id = entries_.at(i).id;
    ids.push_back(id);
    if (batch.valid(id)) continue;
    EntityRecord rec(id);
    impl_->reader.read(id, rec, &only);
    batch.adopt(rec);
  }
  // A batch's samples come from anywhere in the store; keeping what their shards' datasets
  // cached would, over an epoch, keep the whole store (decompressed) in memory.
  impl_->reader.close_datasets();
  return ids;
}

TouchSample TouchSampleSource::sample(const ComponentAccess& entity) const {
  const auto at = position_.find(entity.id());
  if (at == position_.end())
    throw std::invalid_argument("train: entity " + std::to_string(entity.id()) +
                                " is not a sample of this source");
  const Entry& e = entries_[at->second];
  TouchSampleProblem problem{e.id, e.key, "", ""};
  TouchSample s;
  const Verdict v =
      make_sample(entity, impl_->object_points, impl_->labels, impl_->split, false, &s, problem);
  if (v != Verdict::kUsable)
    throw std::runtime_error(
        "train: entity " + std::to_string(e.id) + " (" + e.key + "): " +
        (v == Verdict::kOtherSplit ? std::string("Split changed")
                                   : problem.component + " " + problem.what) +
        " since the run read the store; the store must not change while it trains");
  s.key = e.key;
  s.mesh = e.mesh;
  if (impl_->outside_text) {
    const Eigen::VectorXd& a = impl_->ssc.rows.at(e.id);
    const Eigen::VectorXd& b = impl_->dsc.rows.at(e.id);
    s.ssc_features.assign(a.data(), a.data() + a.size());
    s.dsc_features.assign(b.data(), b.data() + b.size());
  }
  return s;
}

}  // namespace freehoi
