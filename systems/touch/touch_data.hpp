// TOUCH's training samples, read from a sample store (synthetic HOI stores, or the
// WildO2-style stores `freehoi reconstruct` writes). Torch-free: plain arrays; touch_batch.hpp
// turns them into tensors.
//
// The hand's part mask is the set of vertices whose part the DSC names in [hand_contact]
// (Captions.dsc_hand_contact, the 17 part names); when the DSC names none, the sample's
// PartContacts.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "components/captions.hpp"
#include "components/object_mesh.hpp"
#include "engine/entity.hpp"

namespace freehoi {

class ComponentAccess;
class Registry;

struct TouchSample {
  EntityId id = 0;
  std::string key;
  std::vector<float> points;   // (N_O, 3) normalized object points (ObjectPoints.points)
  std::vector<float> normals;  // (N_O, 3)
  float scale_m = 0;           // s_O
  std::array<float, 3> centre_m{};
  std::vector<std::uint8_t> object_contact;  // (N_O,)
  std::vector<std::uint8_t> hand_contact;    // (N_H,)
  std::vector<std::uint8_t> hand_part_mask;  // (N_H,) from the DSC's hand parts
  std::array<float, 61> hand{};  // beta 10, pose 45, global rotation 3, translation 3 (metres)
  std::string ssc, dsc;          // dsc: general, physical and contact sentences joined
  // From a feature file, else empty: (D,) each, or for token features (tokens * D), the
  // caption's tokens one after the other.
  std::vector<float> ssc_features, dsc_features;
  std::uint8_t split = 0;  // SplitKind (0 when the store has no Split)
  // The object's mesh (metres, the mesh frame ObjectPoints.centre_m is in), for the refiner
  // stage's physical losses: loaded only when asked for; samples of the same mesh share one.
  std::shared_ptr<const ObjectMesh> mesh;
};

struct TouchSampleProblem {
  EntityId id = 0;
  std::string key, component, what;
};

// The DSC as one text for the text encoder: the general, physical and object-contact
// sentences, then the hand parts, space-separated.
std::string dsc_text(const Captions& captions);

// Which of the 17 hand parts (hand_parts.hpp) the names list (Captions.dsc_hand_contact).
std::array<bool, 17> hand_parts_named(const std::vector<std::string>& names);

struct OutsideText {
  int dim = 0;
  bool tokens = false;
};

// A training set streamed from a sample store: what `freehoi train`'s data system reads its
// mini-batches from.
//
// The constructor makes one pass over the store (the index pass): it checks every entity as a
// training sample and keeps, for each usable one, only its entity id and key (and, with
// `with_meshes`, a pointer to its object mesh: one copy per distinct mesh, so a store of many
// interactions with a few objects keeps a few meshes). read() then reads the samples a step
// needs from the store again, into a registry per step (batch mode over the
// registry). A run's memory thus holds the mini-batches in flight, not the
// data set: a TouchSample is about 75 KB at N_O = 3000.
//
// Usable: ObjectPoints (N_O points), ManoParams, ContactMaps (N_O object values, N_H hand
// values) and Captions, with ObjectMesh too when `with_meshes`. Anything else is recorded in
// skipped() (entity, key, component, what is wrong) and never stops the pass. `split`: 0 takes
// every sample, otherwise only those of that SplitKind (stores without Split count as train).
//
// Not thread-safe (one StoreReader, which caches open datasets): the training graph reads from
// one serial system. Open it only while nothing writes to the store; the store must stay as it
// was for the source's life (read() throws for an entity that changed).
class TouchSampleSource {
 public:
  // object_points: the N_O the model expects; hand_labels: the hand model's per-vertex part
  // labels (its size is N_H). Throws std::runtime_error when the store cannot be opened.
  TouchSampleSource(const std::string& store_dir, int object_points, std::vector<int> hand_labels,
                    std::uint8_t split = 0, bool with_meshes = false);
  ~TouchSampleSource();
  TouchSampleSource(const TouchSampleSource&) = delete;
  TouchSampleSource& operator=(const TouchSampleSource&) = delete;

  std::size_t size() const { return entries_.size(); }
  EntityId id(std::size_t i) const { return entries_.at(i).id; }
  // Split.sampling_weight of sample i; 0 when it has no Split.
  double sampling_weight(std::size_t i) const { return entries_.at(i).sampling_weight; }
  const std::vector<TouchSampleProblem>& skipped() const { return skipped_; }
  // The distinct object meshes of the usable samples (with_meshes only).
  std::vector<std::shared_ptr<const ObjectMesh>> meshes() const;
  // The words of the usable samples' captions (SSC and the DSC text the model reads;
  // text_words), sorted: the vocabulary a run trained on (RUN/vocabulary.json).
  const std::set<std::string>& words() const { return words_; }

  // Gives the samples their captions' features from a feature file
  // (systems/data/feature_file.hpp, groups "ssc" and "dsc", rows by entity id; vectors or
  // tokens), kept in memory for the samples kept. A sample without both moves to skipped()
  // (component "TextFeatures"). Returns D and whether they are per token. Throws
  // std::runtime_error for a bad file, or groups of different D or layout.
  OutsideText use_text_features(const std::string& path);

  // Reads the entities at these positions (0 .. size() - 1) from the store into `batch`
  // (normally empty: a step's mini-batch as a registry of its entities), with the components
  // sample() needs. Returns their ids in that order (a position given twice is read once).
  std::vector<EntityId> read(const std::vector<std::size_t>& positions, Registry& batch);

  // The training sample of one entity read(): its components as arrays, its pooled mesh and
  // its text features from outside. Thread-safe (it reads only what the constructor and
  // use_text_features made). Throws std::runtime_error naming the entity and the component
  // when it is no longer the usable sample the index pass found (the store changed).
  TouchSample sample(const ComponentAccess& entity) const;

 private:
  struct Entry {
    EntityId id = 0;
    std::string key;
    std::shared_ptr<const ObjectMesh> mesh;
    double sampling_weight = 0;
  };
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<Entry> entries_;
  std::unordered_map<EntityId, std::size_t> position_;  // entries_' index by id
  std::vector<TouchSampleProblem> skipped_;
  std::set<std::string> words_;
};

}  // namespace freehoi
