#include "systems/mesh/point_normals.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <limits>
#include <stdexcept>

namespace freehoi {

PointsXd estimate_normals(const PointsXd& points, const Eigen::Vector3d& viewpoint, int k) {
  if (k < 3) throw std::invalid_argument("estimate_normals: k must be at least 3");
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    (*cloud)[static_cast<std::size_t>(i)].getVector3fMap() = points.row(i).cast<float>();
  PointsXd out(points.rows(), 3);
  out.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (points.rows() < 3) return out;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(std::min<int>(k, static_cast<int>(points.rows())));
  ne.setViewPoint(static_cast<float>(viewpoint.x()), static_cast<float>(viewpoint.y()),
                  static_cast<float>(viewpoint.z()));
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const auto& n = normals[static_cast<std::size_t>(i)];
    out.row(i) << n.normal_x, n.normal_y, n.normal_z;
  }
  return out;
}

}  // namespace freehoi
