#include "systems/recon/object_source.hpp"

#include <Eigen/Geometry>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/recon/instantmesh_frame.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {

namespace fs = std::filesystem;

ObjectMesh InstantMeshDirectory::mesh(const std::string& id, const PairImages&) const {
  for (const std::string& ext : mesh_file_extensions()) {
    const fs::path p = fs::path(dir_) / (id + ext);
    if (!fs::exists(p)) continue;
    MeshLoadSettings load;
    load.drop_degenerate_faces = true;
    return load_mesh_file(p.string(), load);
  }
  throw std::runtime_error("no mesh " + (fs::path(dir_) / (id + ".obj")).string());
}

MeshLibraryRetrieval::MeshLibraryRetrieval(const std::string& store) {
  StoreReader r(store, component_catalog());
  const std::vector<std::string> only{"ObjectMesh", "SourceFile"};
  EntityRecord e;
  for (EntityId id : r.ids()) {
    r.read(id, e, &only);
    const auto* m = e.find<ObjectMesh>();
    if (!m || m->faces.rows() == 0) continue;
    ObjectMesh u = *m;
    const Eigen::RowVector3f lo = u.vertices.colwise().minCoeff(),
                             hi = u.vertices.colwise().maxCoeff();
    const Eigen::RowVector3f c = 0.5f * (lo + hi);
    const float radius = std::max(0.5f * (hi - lo).norm(), 1e-9f);
    u.vertices = (u.vertices.rowwise() - c) / radius;
    meshes_.push_back(std::move(u));
    keys_.push_back(e.find<SourceFile>() ? e.find<SourceFile>()->key : std::to_string(id));
  }
  if (meshes_.empty()) throw std::runtime_error("mesh library " + store + " holds no ObjectMesh");
}

namespace {

// The mask's square crop resized to 64 x 64.
cv::Mat aligned_mask(const cv::Mat& mask) {
  const cv::Rect b = cv::boundingRect(mask);
  if (b.area() == 0) return cv::Mat::zeros(64, 64, CV_8U);
  const int side = std::max(b.width, b.height);
  cv::Mat sq = cv::Mat::zeros(side, side, CV_8U);
  mask(b).copyTo(sq(cv::Rect((side - b.width) / 2, (side - b.height) / 2, b.width, b.height)));
  cv::Mat out;
  cv::resize(sq, out, {64, 64}, 0, 0, cv::INTER_NEAREST);
  return out;
}

}  // namespace

ObjectMesh MeshLibraryRetrieval::mesh(const std::string&, const PairImages& pair) const {
  const cv::Mat target = aligned_mask(pair.ref_mask);
  double best = -1;
  std::size_t best_mesh = 0;
  double best_az = 0;
  const Eigen::Matrix3d Q = canonical_from_y_up();
  for (std::size_t i = 0; i < meshes_.size(); ++i) {
    ObjectMesh c = meshes_[i];
    c.vertices = (c.vertices.cast<double>() * Q.transpose()).cast<float>();  // to z up
    RenderMesh rm;
    rm.vertices = &c.vertices;
    rm.faces = &c.faces;
    for (int a = 0; a < 12; ++a)
      for (double e : {-20.0, 0.0, 15.0, 30.0, 45.0}) {
        const RenderImages img = render(instantmesh_camera(e, 128, 128, 30.0 * a), {rm});
        const cv::Mat m = aligned_mask(img.mask);
        const double inter = cv::countNonZero(m & target), uni = cv::countNonZero(m | target);
        const double iou = uni > 0 ? inter / uni : 0;
        if (iou > best) best = iou, best_mesh = i, best_az = 30.0 * a;
      }
  }
  // Turn the mesh so the winning azimuth becomes the reference view (azimuth 0).
  ObjectMesh out = meshes_[best_mesh];
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(-best_az * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.vertices = (out.vertices.cast<double>() * (turn * Q).transpose()).cast<float>();
  return out;
}

CanonicalObject make_canonical_object(ObjectMesh mesh, std::string source, int num_points,
                                      std::uint64_t seed) {
  CanonicalObject o;
  o.source = std::move(source);
  const ObjectPoints pts = sample_surface_points(mesh, num_points, seed, nullptr, &o.point_colours);
  o.points = pts.points_m();
  o.mesh = std::move(mesh);
  return o;
}

}  // namespace freehoi
