// Feature files: per-entity feature vectors computed outside freehoi, in HDF5 as h5py writes
// them, one group per kind of feature:
//   GROUP/ids       (N,)    uint64   entity ids (freehoi show / query print them)
//   GROUP/features  (N, D)  float    one row per id
// Used for P-FID features (groups "pred" and "gt", Point-E's PointNet++) and for text features
// (groups "ssc" and "dsc", e.g. Qwen-7B's 4096-d caption embeddings).
#pragma once

#include <Eigen/Core>
#include <string>
#include <unordered_map>

#include "engine/entity.hpp"

namespace freehoi {

using FeatureTable = std::unordered_map<EntityId, Eigen::VectorXd>;

// Reads one group. Throws std::runtime_error naming the file and the group when the file is
// not HDF5, a dataset is missing, the shapes are not (N,) and (N, D), or a value is not finite.
FeatureTable read_feature_group(const std::string& path, const std::string& group);

}  // namespace freehoi
