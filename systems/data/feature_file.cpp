#include "systems/data/feature_file.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <vector>

#include "engine/store/hdf5.hpp"

namespace freehoi {

FeatureSequences read_feature_sequences(const std::string& path, const std::string& group) {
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
  const int rank = H5Sget_simple_extent_ndims(feat_s);
  if (H5Sget_simple_extent_ndims(ids_s) != 1 || (rank != 2 && rank != 3))
    throw std::runtime_error(where + group +
                             "/ids must be (N,) and features (N, D), or (N, L, D) with lengths");
  hsize_t n = 0, dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(ids_s, &n, nullptr);
  H5Sget_simple_extent_dims(feat_s, dims, nullptr);
  if (dims[0] != n)
    throw std::runtime_error(where + group + " has " + std::to_string(n) + " ids and " +
                             std::to_string(dims[0]) + " feature rows");
  const hsize_t slots = rank == 3 ? dims[1] : 1, d = rank == 3 ? dims[2] : dims[1];
  std::vector<std::uint64_t> ids(n), lengths(n, 1);
  std::vector<double> values(n * slots * d);
  h5::check_status(H5Dread(ids_d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data()),
                   path + " " + group + "/ids");
  h5::check_status(H5Dread(feat_d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                   path + " " + group + "/features");
  if (rank == 3) {
    h5::Handle len_d = open("lengths");
    h5::Handle len_s(H5Dget_space(len_d));
    hsize_t m = 0;
    if (H5Sget_simple_extent_ndims(len_s) != 1 ||
        (H5Sget_simple_extent_dims(len_s, &m, nullptr), m != n))
      throw std::runtime_error(where + group +
                               "/lengths must be (N,) with N = " + std::to_string(n));
    h5::check_status(
        H5Dread(len_d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, lengths.data()),
        path + " " + group + "/lengths");
  }
  FeatureSequences out;
  out.dim = static_cast<int>(d);
  out.tokens = rank == 3;
  for (hsize_t i = 0; i < n; ++i) {
    const std::string row =
        group + " row " + std::to_string(i) + " (entity " + std::to_string(ids[i]) + ")";
    if (lengths[i] < 1 || lengths[i] > slots)
      throw std::runtime_error(where + row + ": length " + std::to_string(lengths[i]) +
                               ", not in 1.." + std::to_string(slots));
    const Eigen::Map<const Eigen::VectorXd> v(values.data() + i * slots * d,
                                              static_cast<Eigen::Index>(lengths[i] * d));
    if (!v.allFinite()) throw std::runtime_error(where + row + " is not finite");
    out.rows[static_cast<EntityId>(ids[i])] = v;
  }
  return out;
}

FeatureTable read_feature_group(const std::string& path, const std::string& group) {
  FeatureSequences s = read_feature_sequences(path, group);
  if (s.tokens)
    throw std::runtime_error("features file " + path + ": " + group +
                             "/features must be (N, D), one vector per id");
  return std::move(s.rows);
}

}  // namespace freehoi
