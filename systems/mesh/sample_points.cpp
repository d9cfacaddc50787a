#include "systems/mesh/sample_points.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "components/quality.hpp"

namespace freehoi {

namespace {

// splitmix64: a small, well-mixed generator whose output is the same on every platform
// (std::uniform_real_distribution is not specified bit-for-bit, which would break
// reproducibility across standard libraries).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace

ObjectPoints sample_surface_points(
    const ObjectMesh& mesh, int num_points, std::uint64_t seed, double* surface_area_m2,
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>* colours) {
  if (num_points <= 0) throw ComponentError("ObjectPoints", "num_points must be positive");
  const Eigen::Index nf = mesh.faces.rows();
  std::vector<double> cumulative(static_cast<std::size_t>(nf));
  std::vector<Eigen::Vector3d> normals(static_cast<std::size_t>(nf));
  double total = 0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0)).cast<double>().transpose();
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1)).cast<double>().transpose();
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2)).cast<double>().transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double area = 0.5 * n.norm();
    total += area;
    cumulative[static_cast<std::size_t>(f)] = total;
    normals[static_cast<std::size_t>(f)] = area > 0 ? Eigen::Vector3d(n.normalized()) : n;
  }
  if (!(total > 0)) throw ComponentError("ObjectMesh", "surface area is zero");
  if (surface_area_m2) *surface_area_m2 = total;

  SplitMix64 rng{seed};
  std::vector<Eigen::Vector3d> pts(static_cast<std::size_t>(num_points));
  ObjectPoints out;
  out.normals.resize(num_points, 3);
  const bool coloured = mesh.colors.rows() == mesh.vertices.rows();
  if (colours) colours->setConstant(num_points, 3, 0.5);
  for (int k = 0; k < num_points; ++k) {
    const double u = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const Eigen::Index f =
        std::min<Eigen::Index>(static_cast<Eigen::Index>(it - cumulative.begin()), nf - 1);
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0)).cast<double>().transpose();
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1)).cast<double>().transpose();
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2)).cast<double>().transpose();
    // Uniform in the triangle (Osada et al. 2002): sqrt of one uniform, linear in the other.
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    pts[static_cast<std::size_t>(k)] = (1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c;
    if (colours && coloured)
      colours->row(k) = ((1 - r1) * mesh.colors.row(mesh.faces(f, 0)).cast<double>() +
                         r1 * (1 - r2) * mesh.colors.row(mesh.faces(f, 1)).cast<double>() +
                         r1 * r2 * mesh.colors.row(mesh.faces(f, 2)).cast<double>()) /
                        255.0;
    out.normals.row(k) = normals[static_cast<std::size_t>(f)].cast<float>().transpose();
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centre += p;
  centre /= num_points;
  double radius = 0;
  for (const auto& p : pts) radius = std::max(radius, (p - centre).norm());
  if (!(radius > 0)) throw ComponentError("ObjectPoints", "all sampled points coincide");
  out.points.resize(num_points, 3);
  for (int k = 0; k < num_points; ++k)
    out.points.row(k) =
        ((pts[static_cast<std::size_t>(k)] - centre) / radius).cast<float>().transpose();
  out.scale_m = static_cast<float>(radius);
  out.centre_m = centre.cast<float>();
  return out;
}

System make_sample_points_system(const SamplePointsSettings& settings) {
  System s = make_system("sample_points", [settings](EntityId id, const ObjectMesh& mesh,
                                                     ObjectPoints& points, Quality& quality) {
    // Mix the entity id into the run seed so that every entity has its own stream.
    const std::uint64_t seed = SplitMix64{settings.seed ^ (id * 0x9e3779b97f4a7c15ull)}.next();
    double area = 0;
    points = sample_surface_points(mesh, settings.num_points, seed, &area);
    quality.set("surface_area_m2", area);
    quality.set("num_vertices", static_cast<double>(mesh.vertices.rows()));
    quality.set("num_faces", static_cast<double>(mesh.faces.rows()));
  });
  s.settings = settings_to_json(settings);
  return s;
}

}  // namespace freehoi
