// Feature files: per-entity feature vectors computed outside freehoi, in HDF5 as h5py writes
// them, one group per kind of feature:
//   GROUP/ids       (N,)    uint64   entity ids (freehoi show / query print them)
//   GROUP/features  (N, D)  float    one row per id
// or, for token-level features (BERT / MPNet's 768-d last hidden states, one row per token):
//   GROUP/features  (N, L, D) float  each id's tokens, padded to L rows
//   GROUP/lengths   (N,)    integer  how many of the L rows are tokens (1..L; the rest padding)
// Used for P-FID features (groups "pred" and "gt", Point-E's PointNet++) and for text features
// (groups "ssc" and "dsc", e.g. Qwen-7B's 4096-d caption embeddings, or token features).
#pragma once

#include <Eigen/Core>
#include <string>
#include <unordered_map>

#include "engine/entity.hpp"

namespace freehoi {

using FeatureTable = std::unordered_map<EntityId, Eigen::VectorXd>;

// Reads one (N, D) group. Throws std::runtime_error naming the file and the group when the
// file is not HDF5, a dataset is missing, the shapes are not (N,) and (N, D), or a value is not
// finite.
FeatureTable read_feature_group(const std::string& path, const std::string& group);

// One group of either layout. rows[id] holds the id's tokens one after the other, row-major:
// (tokens * dim) values; an (N, D) group gives one token per id (tokens = false).
struct FeatureSequences {
  int dim = 0;          // D
  bool tokens = false;  // the (N, L, D) layout
  FeatureTable rows;
};
// Throws as read_feature_group does, and when lengths is missing for (N, L, D) features, is
// not (N,), or a length is outside 1..L.
FeatureSequences read_feature_sequences(const std::string& path, const std::string& group);

}  // namespace freehoi
