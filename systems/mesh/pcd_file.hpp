// Point clouds as PCD files (PCL's format), written and read with PCL's io: binary, fields
// x y z (and normal_x normal_y normal_z when the cloud has normals), float32. Units are the
// caller's (freehoi writes metres).
#pragma once

#include <string>

#include "engine/field.hpp"

namespace freehoi {

struct PointCloudData {
  PointsXf points;   // (N, 3)
  PointsXf normals;  // (N, 3), or empty
};

// Throws std::runtime_error naming the path (and PCL's reason) when the file cannot be written,
// std::invalid_argument when normals are given with another row count than points.
void write_pcd(const std::string& path, const PointCloudData& cloud);

// Any PCD PCL reads (ascii, binary, binary_compressed). normals are filled when the file has
// normal_x/normal_y/normal_z. Throws std::runtime_error naming the path when it cannot be read.
PointCloudData read_pcd(const std::string& path);

}  // namespace freehoi
