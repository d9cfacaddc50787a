#include "systems/mesh/seal.hpp"

#include <Eigen/Geometry>
#include <map>
#include <tuple>

namespace freehoi {

SealTopology seal_topology(const PointsXf& vertices, const FacesXi& mesh_faces) {
  SealTopology t;
  std::map<std::tuple<float, float, float>, int> index_of;
  t.remap.resize(static_cast<std::size_t>(vertices.rows()));
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
    const auto key = std::make_tuple(vertices(i, 0), vertices(i, 1), vertices(i, 2));
    auto [it, inserted] = index_of.emplace(key, static_cast<int>(t.representative.size()));
    if (inserted) t.representative.push_back(static_cast<int>(i));
    t.remap[static_cast<std::size_t>(i)] = it->second;
  }
  t.welded_count = static_cast<int>(t.representative.size());
  std::vector<std::array<int, 3>> faces;
  for (Eigen::Index f = 0; f < mesh_faces.rows(); ++f) {
    const std::array<int, 3> tri = {t.remap[static_cast<std::size_t>(mesh_faces(f, 0))], t.remap[static_cast<std::size_t>(mesh_faces(f, 1))],
                                    t.remap[static_cast<std::size_t>(mesh_faces(f, 2))]};
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2]) faces.push_back(tri);
  }
  // Boundary edges: directed edges whose reverse is absent. Each maps start -> end.
  std::map<std::pair<int, int>, int> count;
  for (auto& tri : faces)
    for (int k = 0; k < 3; ++k) ++count[{tri[k], tri[(k + 1) % 3]}];
  std::map<int, int> next;
  for (auto& [e, n] : count)
    if (!count.count({e.second, e.first})) next[e.first] = e.second;
  while (!next.empty()) {
    std::vector<int> loop;
    int v = next.begin()->first;
    while (next.count(v)) {
      loop.push_back(v);
      const int w = next[v];
      next.erase(v);
      v = w;
    }
    if (loop.size() < 3) continue;
    const int centre = t.welded_count + static_cast<int>(t.loops.size());
    // The boundary runs a -> b in the existing faces; the cap must use b -> a.
    for (std::size_t k = 0; k < loop.size(); ++k) faces.push_back({loop[(k + 1) % loop.size()], loop[k], centre});
    t.loops.push_back(std::move(loop));
  }
  t.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) t.faces.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return t;
}

PointsXd sealed_positions(const SealTopology& t, const PointsXd& vertices) {
  PointsXd out(t.sealed_count(), 3);
  for (int i = 0; i < t.welded_count; ++i) out.row(i) = vertices.row(t.representative[static_cast<std::size_t>(i)]);
  for (std::size_t k = 0; k < t.loops.size(); ++k) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int i : t.loops[k]) c += out.row(i);
    out.row(t.welded_count + static_cast<Eigen::Index>(k)) = c / static_cast<double>(t.loops[k].size());
  }
  return out;
}

ObjectMesh seal_mesh(const ObjectMesh& mesh, std::size_t* loops_closed) {
  const SealTopology t = seal_topology(mesh.vertices, mesh.faces);
  if (loops_closed) *loops_closed = t.loops.size();
  ObjectMesh out;
  // Centroids in float, as the welded vertices are.
  PointsXf v(t.sealed_count(), 3);
  for (int i = 0; i < t.welded_count; ++i) v.row(i) = mesh.vertices.row(t.representative[static_cast<std::size_t>(i)]);
  for (std::size_t k = 0; k < t.loops.size(); ++k) {
    Eigen::RowVector3f c = Eigen::RowVector3f::Zero();
    for (int i : t.loops[k]) c += v.row(i);
    v.row(t.welded_count + static_cast<Eigen::Index>(k)) = c / static_cast<float>(t.loops[k].size());
  }
  out.vertices = v;
  out.faces = t.faces;
  return out;
}

double enclosed_volume_m3(const ObjectMesh& m) {
  double v = 0;
  auto p = [&](Eigen::Index i) { return Eigen::Vector3d(m.vertices.row(i).transpose().cast<double>()); };
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) v += p(m.faces(f, 0)).dot(p(m.faces(f, 1)).cross(p(m.faces(f, 2))));
  return v / 6.0;
}

}  // namespace freehoi
