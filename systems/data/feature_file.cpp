#include "systems/data/feature_file.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <vector>

#include "engine/store/hdf5.hpp"

namespace freehoi {

FeatureTable read_feature_group(const std::string& path, const std::string& group) {
  h5::quiet();
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw std::runtime_error("features file " + path + ": cannot open as HDF5");
  const std::string where = "features file " + path + ": ";
  auto open = [&](const std::string& name) {
    const std::string full = group + "/" + name;
    if (!h5::exists(file, full)) throw std::runtime_error(where + "no dataset '" + full + "'");
    return h5::Handle(H5Dopen2(file, full.c_str(), H5P_DEFAULT));
  };
  h5::Handle ids_d = open("ids"), feat_d = open("features");
  h5::Handle ids_s(H5Dget_space(ids_d)), feat_s(H5Dget_space(feat_d));
  hsize_t n = 0, dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(ids_s) != 1 || H5Sget_simple_extent_ndims(feat_s) != 2)
    throw std::runtime_error(where + group + "/ids must be (N,) and features (N, D)");
  H5Sget_simple_extent_dims(ids_s, &n, nullptr);
  H5Sget_simple_extent_dims(feat_s, dims, nullptr);
  if (dims[0] != n)
    throw std::runtime_error(where + group + " has " + std::to_string(n) + " ids and " +
                             std::to_string(dims[0]) + " feature rows");
  std::vector<std::uint64_t> ids(n);
  std::vector<double> values(n * dims[1]);
  h5::check_status(H5Dread(ids_d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data()),
                   path + " " + group + "/ids");
  h5::check_status(H5Dread(feat_d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                   path + " " + group + "/features");
  FeatureTable out;
  for (hsize_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::VectorXd> row(values.data() + i * dims[1],
                                                static_cast<Eigen::Index>(dims[1]));
    if (!row.allFinite())
      throw std::runtime_error(where + group + "/features row " + std::to_string(i) + " (entity " +
                               std::to_string(ids[i]) + ") is not finite");
    out[static_cast<EntityId>(ids[i])] = row;
  }
  return out;
}

}  // namespace freehoi
