#include "systems/recon/contact_zone_icp.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_lm.h>
#include <pcl/registration/warp_point_rigid.h>

#include <cmath>

namespace freehoi {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// TransformationEstimationLM refuses fewer correspondences than this (whatever the warp's
// degrees of freedom), with a message on stderr.
constexpr int kLmMinCorrespondences = 4;

// PCL ships 3- and 6-DOF rigid warps; the hand's depth needs one degree of freedom: a
// translation by p[0] along a fixed unit vector u.
class WarpAlongRay
    : public pcl::registration::WarpPointRigid<pcl::PointXYZ, pcl::PointXYZ, double> {
 public:
  explicit WarpAlongRay(const Eigen::Vector3d& u) : WarpPointRigid(1), u_(u) {
    transform_matrix_.setIdentity();
  }
  void setParam(const VectorX& p) override {
    transform_matrix_.setIdentity();
    transform_matrix_.block<3, 1>(0, 3) = p[0] * u_;
  }

 private:
  Eigen::Vector3d u_;
};

Cloud::Ptr to_cloud(const PointsXd& p) {
  Cloud::Ptr c(new Cloud);
  c->resize(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    (*c)[static_cast<std::size_t>(i)] = pcl::PointXYZ(
        static_cast<float>(p(i, 0)), static_cast<float>(p(i, 1)), static_cast<float>(p(i, 2)));
  return c;
}

// Truncated RMS distance (metres) from the zone shifted by `shift` to the nearest hand vertex:
// sqrt(mean over all zone points of min(d^2, d_max^2)), so that a shift which brings more
// points within d_max is not counted against itself. *pairs: the points within d_max.
double rms(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const PointsXd& zone,
           const Eigen::Vector3d& shift, double d_max, int* pairs = nullptr) {
  std::vector<int> index(1);
  std::vector<float> d2(1);
  double sum = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < zone.rows(); ++i) {
    const Eigen::Vector3d z = zone.row(i).transpose() + shift;
    const pcl::PointXYZ q(static_cast<float>(z.x()), static_cast<float>(z.y()),
                          static_cast<float>(z.z()));
    if (tree.nearestKSearch(q, 1, index, d2) == 1 && d2[0] < d_max * d_max) {
      sum += d2[0];
      ++n;
    } else {
      sum += d_max * d_max;
    }
  }
  if (pairs) *pairs = n;
  return zone.rows() ? std::sqrt(sum / static_cast<double>(zone.rows())) : 0.0;
}

}  // namespace

ContactZoneIcpResult icp_contact_zone(const PointsXd& hand_vertices, const PointsXd& zone,
                                      const ContactZoneIcpSettings& s) {
  ContactZoneIcpResult r;
  r.zone_points = static_cast<int>(zone.rows());
  if (zone.rows() < kLmMinCorrespondences || hand_vertices.rows() < kLmMinCorrespondences)
    return r;
  const Eigen::Vector3d mean = hand_vertices.colwise().mean().transpose();
  if (mean.norm() <= 0) return r;
  r.ray = mean.normalized();

  const Cloud::Ptr source = to_cloud(zone), target = to_cloud(hand_vertices);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  int pairs = 0;
  r.rms_before_m = rms(tree, zone, Eigen::Vector3d::Zero(), s.max_correspondence_m, &pairs);
  if (pairs < kLmMinCorrespondences) return r;  // too little to align (PCL would complain)

  using Estimation =
      pcl::registration::TransformationEstimationLM<pcl::PointXYZ, pcl::PointXYZ, double>;
  auto estimation = std::make_shared<Estimation>();
  estimation->setWarpFunction(std::make_shared<WarpAlongRay>(r.ray));
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ, double> icp;
  icp.setTransformationEstimation(estimation);
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(s.max_correspondence_m);
  icp.setMaximumIterations(s.iterations);
  icp.setTransformationEpsilon(1e-12);
  icp.setEuclideanFitnessEpsilon(1e-14);
  Cloud aligned;
  icp.align(aligned);
  if (!icp.hasConverged()) return r;
  const Eigen::Matrix4d T = icp.getFinalTransformation();
  r.shift_m = T.block<3, 1>(0, 3).dot(r.ray);
  r.rms_after_m = rms(tree, zone, r.shift_m * r.ray, s.max_correspondence_m);
  r.applied = std::isfinite(r.shift_m) && std::abs(r.shift_m) <= s.max_shift_m &&
              r.rms_after_m <= r.rms_before_m;
  if (!r.applied) r.rms_after_m = r.rms_before_m;
  return r;
}

}  // namespace freehoi
