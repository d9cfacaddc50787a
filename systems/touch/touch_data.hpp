// TOUCH's training samples, read from a sample store (synthetic HOI stores, or the
// WildO2-style stores `freehoi reconstruct` writes). Torch-free: plain arrays; touch_batch.hpp
// turns them into tensors.
//
// A usable sample has ObjectPoints (N_O points), ManoParams, ContactMaps (N_O object values,
// N_H hand values) and Captions. The hand's part mask is the set of vertices whose part the
// DSC names in [hand_contact] (Captions.dsc_hand_contact, the 17 part names); when the DSC
// names none, the sample's PartContacts. A sample that lacks a component or has the wrong
// sizes is skipped and reported (entity, component, what is wrong); it never stops the load.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/captions.hpp"
#include "components/object_mesh.hpp"
#include "engine/entity.hpp"

namespace freehoi {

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

struct TouchData {
  std::vector<TouchSample> samples;
  std::vector<TouchSampleProblem> skipped;
};

// The DSC as one text for the text encoder: the general, physical and object-contact
// sentences, then the hand parts, space-separated.
std::string dsc_text(const Captions& captions);

// Which of the 17 hand parts (hand_parts.hpp) the names list (Captions.dsc_hand_contact).
std::array<bool, 17> hand_parts_named(const std::vector<std::string>& names);

// Reads every entity of `store_dir`. object_points: the N_O the model expects; hand_labels:
// the hand model's per-vertex part labels (its size is N_H). `split`: 0 takes every sample,
// otherwise only those of that SplitKind (stores without Split count as train).
// `with_meshes`: keep each sample's ObjectMesh (TouchSample::mesh); a sample without one is
// skipped (component "ObjectMesh").
// Throws std::runtime_error when the store cannot be opened.
// Gives each sample its captions' features from a feature file (systems/data/feature_file.hpp,
// groups "ssc" and "dsc", rows by entity id; vectors or tokens). A sample without both moves to
// `skipped` (component "TextFeatures"). Returns D and whether they are per token. Throws
// std::runtime_error for a bad file, or groups of different D or layout.
struct OutsideText {
  int dim = 0;
  bool tokens = false;
};
OutsideText attach_text_features(TouchData& data, const std::string& path);

TouchData load_touch_samples(const std::string& store_dir, int object_points,
                             const std::vector<int>& hand_labels, std::uint8_t split = 0,
                             bool with_meshes = false);

}  // namespace freehoi
