// The hand model file: plain HDF5 datasets (float64 unless stated), readable with h5py.
//   v_template (V,3) m · faces (F,3) int32 · weights (V,16) · shapedirs (V,3,10) m ·
//   posedirs (V,3,135) m (optional) · tip_vertices (5,) int32 · hands_components (45,45) ·
//   hands_mean (45,) · parents (16,) int32 (root -1) and either J_regressor (16,V) (MANO:
//   joints regressed from the shaped mesh) or joint_template (16,3) + joint_shapedirs (16,3,10).
//   Attributes: name, side ("right"/"left"), source.
#include <hdf5.h>

#include <stdexcept>

#include "engine/store/hdf5.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

namespace {

struct Array {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

bool has(hid_t file, const char* name) { return H5Lexists(file, name, H5P_DEFAULT) > 0; }

Array read_array(hid_t file, const std::string& path, const char* name) {
  if (!has(file, name)) throw std::runtime_error("hand model file " + path + ": no dataset '" + name + "'");
  h5::Handle d(H5Dopen2(file, name, H5P_DEFAULT));
  if (!d.valid()) throw std::runtime_error("hand model file " + path + ": cannot open '" + name + "'");
  h5::Handle space(H5Dget_space(d));
  Array a;
  a.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, a.dims.data(), nullptr);
  std::size_t n = 1;
  for (auto x : a.dims) n *= x;
  a.values.resize(n);
  if (n && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) < 0)
    throw std::runtime_error("hand model file " + path + ": cannot read '" + name + "' as numbers");
  return a;
}

void expect_dims(const Array& a, const std::string& path, const char* name, std::vector<hsize_t> dims) {
  if (a.dims != dims) {
    std::string want, got;
    for (auto d : dims) want += (want.empty() ? "" : ",") + std::to_string(d);
    for (auto d : a.dims) got += (got.empty() ? "" : ",") + std::to_string(d);
    throw std::runtime_error("hand model file " + path + ": '" + name + "' has shape (" + got +
                             "), expected (" + want + ")");
  }
}

void write_array(hid_t file, const char* name, std::vector<hsize_t> dims, const double* values) {
  h5::Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  h5::Handle d(h5::check(H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name));
  h5::check_status(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), name);
}

void write_ints(hid_t file, const char* name, std::vector<hsize_t> dims, const std::int32_t* values) {
  h5::Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  h5::Handle d(h5::check(H5Dcreate2(file, name, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name));
  h5::check_status(H5Dwrite(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), name);
}

}  // namespace

HandModel load_hand_model_file(const std::string& path) {
  h5::quiet();
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw std::runtime_error("hand model file " + path + ": cannot open as HDF5");
  HandModel h;
  h.name = h5::has_attr(file, "name") ? h5::read_attr_string(file, "name") : path;
  const std::string side = h5::has_attr(file, "side") ? h5::read_attr_string(file, "side") : "right";
  if (side != "right" && side != "left")
    throw std::runtime_error("hand model file " + path + ": side '" + side + "' is not right or left");
  h.side = side == "left" ? HandSide::kLeft : HandSide::kRight;

  const Array vt = read_array(file, path, "v_template");
  if (vt.dims.size() != 2 || vt.dims[1] != 3) throw std::runtime_error("hand model file " + path + ": v_template must be (V,3)");
  const hsize_t nv = vt.dims[0];
  h.v_template = Eigen::Map<const PointsXd>(vt.values.data(), static_cast<Eigen::Index>(nv), 3);
  const Array f = read_array(file, path, "faces");
  if (f.dims.size() != 2 || f.dims[1] != 3) throw std::runtime_error("hand model file " + path + ": faces must be (F,3)");
  h.faces.resize(static_cast<Eigen::Index>(f.dims[0]), 3);
  for (std::size_t i = 0; i < f.values.size(); ++i) h.faces.data()[i] = static_cast<std::int32_t>(f.values[i]);
  const Array w = read_array(file, path, "weights");
  expect_dims(w, path, "weights", {nv, 16});
  h.weights = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor>>(w.values.data(), static_cast<Eigen::Index>(nv), 16);
  const Array sd = read_array(file, path, "shapedirs");
  expect_dims(sd, path, "shapedirs", {nv, 3, 10});
  h.shape_dirs = Eigen::Map<const HandModel::RowMatrixXd>(sd.values.data(), static_cast<Eigen::Index>(3 * nv), 10);
  if (has(file, "posedirs")) {
    const Array pd = read_array(file, path, "posedirs");
    expect_dims(pd, path, "posedirs", {nv, 3, 135});
    h.pose_dirs = Eigen::Map<const HandModel::RowMatrixXd>(pd.values.data(), static_cast<Eigen::Index>(3 * nv), 135);
  }
  const Array parents = read_array(file, path, "parents");
  expect_dims(parents, path, "parents", {16});
  for (int j = 0; j < 16; ++j)
    if (static_cast<int>(parents.values[static_cast<std::size_t>(j)]) != HandModel::kParents[static_cast<std::size_t>(j)])
      throw std::runtime_error("hand model file " + path + ": kinematic tree differs from MANO's at joint " + std::to_string(j));
  if (has(file, "J_regressor")) {
    const Array jr = read_array(file, path, "J_regressor");
    expect_dims(jr, path, "J_regressor", {16, nv});
    const Eigen::Map<const Eigen::Matrix<double, 16, Eigen::Dynamic, Eigen::RowMajor>> reg(jr.values.data(), 16, static_cast<Eigen::Index>(nv));
    h.joint_template = reg * h.v_template;
    for (int k = 0; k < 10; ++k)
      for (int c = 0; c < 3; ++c) {
        Eigen::VectorXd col(static_cast<Eigen::Index>(nv));
        for (hsize_t v = 0; v < nv; ++v) col[static_cast<Eigen::Index>(v)] = h.shape_dirs(static_cast<Eigen::Index>(3 * v + c), k);
        const Eigen::Matrix<double, 16, 1> jc = reg * col;
        for (int j = 0; j < 16; ++j) h.joint_shape_dirs(3 * j + c, k) = jc[j];
      }
  } else {
    const Array jt = read_array(file, path, "joint_template");
    expect_dims(jt, path, "joint_template", {16, 3});
    h.joint_template = Eigen::Map<const Eigen::Matrix<double, 16, 3, Eigen::RowMajor>>(jt.values.data());
    const Array js = read_array(file, path, "joint_shapedirs");
    expect_dims(js, path, "joint_shapedirs", {16, 3, 10});
    h.joint_shape_dirs = Eigen::Map<const Eigen::Matrix<double, 48, 10, Eigen::RowMajor>>(js.values.data());
  }
  const Array tips = read_array(file, path, "tip_vertices");
  expect_dims(tips, path, "tip_vertices", {5});
  for (int i = 0; i < 5; ++i) h.tip_vertices[static_cast<std::size_t>(i)] = static_cast<int>(tips.values[static_cast<std::size_t>(i)]);
  const Array pc = read_array(file, path, "hands_components");
  expect_dims(pc, path, "hands_components", {45, 45});
  h.pca_components = Eigen::Map<const Eigen::Matrix<double, 45, 45, Eigen::RowMajor>>(pc.values.data());
  const Array pm = read_array(file, path, "hands_mean");
  expect_dims(pm, path, "hands_mean", {45});
  h.pca_mean = Eigen::Map<const Eigen::Matrix<double, 45, 1>>(pm.values.data());
  try {
    h.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("hand model file " + path + ": " + e.what());
  }
  return h;
}

void save_hand_model(const HandModel& h, const std::string& path) {
  h.validate();
  h5::quiet();
  h5::Handle file(h5::check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path));
  const hsize_t nv = static_cast<hsize_t>(h.num_vertices());
  write_array(file, "v_template", {nv, 3}, h.v_template.data());
  write_ints(file, "faces", {static_cast<hsize_t>(h.faces.rows()), 3}, h.faces.data());
  write_array(file, "weights", {nv, 16}, h.weights.data());
  write_array(file, "shapedirs", {nv, 3, 10}, h.shape_dirs.data());
  if (h.pose_dirs.size()) write_array(file, "posedirs", {nv, 3, 135}, h.pose_dirs.data());
  const Eigen::Matrix<double, 48, 10, Eigen::RowMajor> js = h.joint_shape_dirs;
  write_array(file, "joint_template", {16, 3}, h.joint_template.data());
  write_array(file, "joint_shapedirs", {16, 3, 10}, js.data());
  std::array<std::int32_t, 16> parents;
  for (int j = 0; j < 16; ++j) parents[static_cast<std::size_t>(j)] = HandModel::kParents[static_cast<std::size_t>(j)];
  write_ints(file, "parents", {16}, parents.data());
  std::array<std::int32_t, 5> tips;
  for (int i = 0; i < 5; ++i) tips[static_cast<std::size_t>(i)] = h.tip_vertices[static_cast<std::size_t>(i)];
  write_ints(file, "tip_vertices", {5}, tips.data());
  write_array(file, "hands_components", {45, 45}, h.pca_components.data());
  write_array(file, "hands_mean", {45}, h.pca_mean.data());
  h5::write_attr_string(file, "name", h.name);
  h5::write_attr_string(file, "side", h.side == HandSide::kLeft ? "left" : "right");
  h5::write_attr_string(file, "source", "freehoi save_hand_model");
}

}  // namespace freehoi
