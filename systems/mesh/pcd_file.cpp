#include "systems/mesh/pcd_file.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <stdexcept>

namespace freehoi {

void write_pcd(const std::string& path, const PointCloudData& c) {
  if (c.normals.size() && c.normals.rows() != c.points.rows())
    throw std::invalid_argument("write_pcd " + path + ": " + std::to_string(c.normals.rows()) +
                                " normals for " + std::to_string(c.points.rows()) + " points");
  const auto n = static_cast<std::size_t>(c.points.rows());
  int rc = 0;
  if (c.normals.size()) {
    pcl::PointCloud<pcl::PointNormal> cloud;
    cloud.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      cloud[i].getVector3fMap() = c.points.row(r);
      cloud[i].getNormalVector3fMap() = c.normals.row(r);
    }
    rc = pcl::io::savePCDFileBinary(path, cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    cloud.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      cloud[i].getVector3fMap() = c.points.row(static_cast<Eigen::Index>(i));
    rc = pcl::io::savePCDFileBinary(path, cloud);
  }
  if (rc != 0) throw std::runtime_error("cannot write the PCD file " + path);
}

PointCloudData read_pcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // The header first: PCL 1.13's read() crashes on a file whose header has no fields (any
  // non-PCD file), so such files are refused here.
  if (reader.readHeader(path, blob) != 0 || blob.fields.empty())
    throw std::runtime_error("cannot read the PCD file " + path + " (no PCD header PCL reads)");
  bool has_xyz[3] = {false, false, false};
  for (const auto& f : blob.fields)
    for (int k = 0; k < 3; ++k) has_xyz[k] |= f.name == std::string(1, "xyz"[k]);
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2])
    throw std::runtime_error("the PCD file " + path + " has no x, y, z fields");
  if (blob.width * blob.height == 0) return {};
  if (reader.read(path, blob) != 0)
    throw std::runtime_error("cannot read the PCD file " + path +
                             " (its body is not what its "
                             "header says)");
  bool has_normals = false;
  for (const auto& f : blob.fields) has_normals |= f.name == "normal_x";
  PointCloudData out;
  if (has_normals) {
    pcl::PointCloud<pcl::PointNormal> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    out.points.resize(static_cast<Eigen::Index>(cloud.size()), 3);
    out.normals.resize(static_cast<Eigen::Index>(cloud.size()), 3);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      out.points.row(static_cast<Eigen::Index>(i)) = cloud[i].getVector3fMap();
      out.normals.row(static_cast<Eigen::Index>(i)) = cloud[i].getNormalVector3fMap();
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    out.points.resize(static_cast<Eigen::Index>(cloud.size()), 3);
    for (std::size_t i = 0; i < cloud.size(); ++i)
      out.points.row(static_cast<Eigen::Index>(i)) = cloud[i].getVector3fMap();
  }
  return out;
}

}  // namespace freehoi
