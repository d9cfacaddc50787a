#include "systems/touch/refiner_scene.hpp"

#include <tbb/parallel_for.h>

#include <stdexcept>
#include <string>

#include "systems/hand/hand_jacobian.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

namespace {

PointsXd points_m(const TouchSample& s) {
  const auto n = static_cast<Eigen::Index>(s.points.size() / 3);
  PointsXd p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      p(i, k) = static_cast<double>(s.points[static_cast<std::size_t>(3 * i + k)]) * s.scale_m +
                s.centre_m[static_cast<std::size_t>(k)];
  return p;
}

}  // namespace

RefinerObjects::RefinerObjects(const std::vector<std::shared_ptr<const ObjectMesh>>& meshes,
                               const HandModel& hand, double touch_m)
    : hand_(hand), touch_m_(touch_m) {
  std::vector<const ObjectMesh*> distinct;
  for (const auto& m : meshes)
    if (m && objects_.emplace(m.get(), nullptr).second) distinct.push_back(m.get());
  std::vector<std::unique_ptr<Object>> built(distinct.size());
  tbb::parallel_for(std::size_t{0}, distinct.size(), [&](std::size_t i) {
    const ObjectMesh sealed = seal_mesh(*distinct[i]);
    built[i] = std::unique_ptr<Object>(
        new Object{MeshDistance(sealed.vertices.cast<double>(), sealed.faces),
                   InsideTest(sealed.vertices, sealed.faces)});
  });
  for (std::size_t i = 0; i < distinct.size(); ++i) objects_[distinct[i]] = std::move(built[i]);
}

RefinerObjects::~RefinerObjects() = default;

HoiScene RefinerObjects::scene(const TouchSample& s) const {
  const auto it = s.mesh ? objects_.find(s.mesh.get()) : objects_.end();
  if (it == objects_.end() || !it->second)
    throw std::invalid_argument("entity " + std::to_string(s.id) + " (" + s.key +
                                "): its ObjectMesh is not among the refiner's objects");
  const MeshDistance& surface = it->second->surface;
  HoiScene scene;
  scene.object_surface = &surface;
  scene.object_inside = &it->second->inside;
  scene.object_points = points_m(s);
  // The contact targets that touch in the ground truth.
  const HandParameterVector x =
      Eigen::Map<const Eigen::Matrix<float, kHandParameters, 1>>(s.hand.data()).cast<double>();
  const PointsXd verts =
      pose_hand(hand_, unpack_hand_parameters(x, hand_.side)).vertices.cast<double>();
  const PointsXd& obj = scene.object_points;
  scene.hand_contact.assign(s.hand_contact.size(), 0);
  for (std::size_t v = 0; v < s.hand_contact.size() && v < std::size_t(verts.rows()); ++v)
    if (s.hand_contact[v] &&
        surface.closest(verts.row(static_cast<Eigen::Index>(v)).transpose()).distance <= touch_m_)
      scene.hand_contact[v] = 1;
  scene.object_contact.assign(s.object_contact.size(), 0);
  for (std::size_t o = 0; o < s.object_contact.size() && o < std::size_t(obj.rows()); ++o)
    if (s.object_contact[o] &&
        ((verts.rowwise() - obj.row(static_cast<Eigen::Index>(o))).rowwise().squaredNorm())
                .minCoeff() <= touch_m_ * touch_m_)
      scene.object_contact[o] = 1;
  return scene;
}

}  // namespace freehoi
