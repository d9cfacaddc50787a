#include "systems/eval/diversity.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace freehoi {

Eigen::Matrix<double, 21, 3, Eigen::RowMajor> canonical_keypoints_cm(const Joints21f& k) {
  const Eigen::Vector3d wrist = k.row(0).cast<double>().transpose();
  const Eigen::Vector3d middle = k.row(9).cast<double>().transpose() - wrist;  // middle MCP
  const Eigen::Vector3d index = k.row(5).cast<double>().transpose() - wrist;   // index MCP
  const Eigen::Vector3d y = -middle.normalized();
  Eigen::Vector3d z = middle.cross(index);
  z = (z - z.dot(y) * y).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d R;  // rows: the canonical axes in world coordinates
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Eigen::Matrix<double, 21, 3, Eigen::RowMajor> out;
  for (int i = 0; i < 21; ++i) out.row(i) = (100.0 * R * (k.row(i).cast<double>().transpose() - wrist)).transpose();
  return out;
}

DiversityScores kmeans_diversity(const Eigen::MatrixXd& features, int clusters, unsigned seed) {
  const int n = static_cast<int>(features.rows());
  if (n == 0) throw std::invalid_argument("diversity: no samples");
  DiversityScores s;
  s.clusters = std::min(clusters, n);
  cv::Mat data(n, static_cast<int>(features.cols()), CV_32F);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < features.cols(); ++j) data.at<float>(i, j) = static_cast<float>(features(i, j));
  cv::Mat labels, centres;
  cv::theRNG().state = 0x9E3779B97F4A7C15ull ^ seed;  // cv::kmeans draws from this thread's RNG
  cv::kmeans(data, s.clusters, labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 300, 1e-6), 10,
             cv::KMEANS_PP_CENTERS, centres);
  std::vector<int> count(static_cast<std::size_t>(s.clusters), 0);
  s.assignment.resize(static_cast<std::size_t>(n));
  // Centroids recomputed in double from the assignment.
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(s.clusters, features.cols());
  for (int i = 0; i < n; ++i) {
    const int c = labels.at<int>(i);
    s.assignment[static_cast<std::size_t>(i)] = c;
    ++count[static_cast<std::size_t>(c)];
    mean.row(c) += features.row(i);
  }
  for (int c = 0; c < s.clusters; ++c)
    if (count[static_cast<std::size_t>(c)]) mean.row(c) /= count[static_cast<std::size_t>(c)];
  double distance = 0;
  for (int i = 0; i < n; ++i) distance += (features.row(i) - mean.row(s.assignment[static_cast<std::size_t>(i)])).norm();
  s.cluster_size_cm = distance / n;
  for (int c : count)
    if (c) {
      const double p = static_cast<double>(c) / n;
      s.entropy -= p * std::log(p);
    }
  return s;
}

DiversityScores grasp_diversity(const std::vector<Joints21f>& keypoints, int clusters, unsigned seed) {
  Eigen::MatrixXd f(static_cast<Eigen::Index>(keypoints.size()), 63);
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const auto c = canonical_keypoints_cm(keypoints[i]);
    f.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::Matrix<double, 1, 63>>(c.data());
  }
  return kmeans_diversity(f, clusters, seed);
}

}  // namespace freehoi
