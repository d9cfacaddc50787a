// Diversity of generated grasps, as HALO defines it (used by ContactGen and the paper):
// 21 keypoints canonicalized (wrist at the origin; wrist -> middle MCP along -y; the normal of
// (wrist -> middle MCP) x (wrist -> index MCP) along +z), in cm, flattened to 63 values;
// K-means with 20 clusters (OpenCV's cv::kmeans, k-means++ seeding, 10 attempts, fixed seed);
// entropy = natural-log entropy of the cluster counts (at most ln 20), cluster size = mean
// distance of the samples to their centroid, cm.
#pragma once

#include <vector>

#include "engine/field.hpp"

namespace freehoi {

// Canonical keypoints in cm: rows as the input's 21 keypoints (metres).
Eigen::Matrix<double, 21, 3, Eigen::RowMajor> canonical_keypoints_cm(const Joints21f& keypoints_m);

struct DiversityScores {
  double entropy = 0;          // nats
  double cluster_size_cm = 0;  // mean distance to the assigned centroid
  int clusters = 0;            // min(20, samples)
  std::vector<int> assignment;
};

// features: one row per sample (the 63 canonical coordinates, or anything else).
DiversityScores kmeans_diversity(const Eigen::MatrixXd& features, int clusters = 20, unsigned seed = 0);
DiversityScores grasp_diversity(const std::vector<Joints21f>& keypoints_m, int clusters = 20, unsigned seed = 0);

}  // namespace freehoi
