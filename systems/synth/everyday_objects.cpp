#include "systems/synth/everyday_objects.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

#include "engine/source_file.hpp"

namespace freehoi {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSegments = 48;  // vertices around each ring

// Uniform draws from std::mt19937_64's raw bits: the std distributions differ between standard
// libraries, and the same seed must give the same object everywhere.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double operator()(double lo, double hi) {
    const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }

 private:
  std::mt19937_64 rng_;
};

// A closed surface of a sphere's topology: a pole, rings of kSegments points, a pole.
struct Part {
  Eigen::Vector3d first_pole, last_pole;
  std::vector<std::vector<Eigen::Vector3d>> rings;

  void translate(const Eigen::Vector3d& d) {
    first_pole += d, last_pole += d;
    for (auto& r : rings)
      for (auto& p : r) p += d;
  }
};

// Appends `part`, its faces turned outward (by the sign of the volume they enclose).
void append(ObjectMesh& mesh, const Part& part) {
  const int m = kSegments, n = static_cast<int>(part.rings.size());
  const int base = static_cast<int>(mesh.vertices.rows());
  const int count = 2 + n * m;
  mesh.vertices.conservativeResize(base + count, 3);
  auto put = [&](int i, const Eigen::Vector3d& p) {
    mesh.vertices.row(base + i) = p.cast<float>().transpose();
  };
  put(0, part.first_pole);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) put(1 + i * m + j, part.rings[i][j]);
  put(count - 1, part.last_pole);
  auto ring = [&](int i, int j) { return base + 1 + i * m + (j % m); };
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < m; ++j) faces.emplace_back(base, ring(0, j + 1), ring(0, j));
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j < m; ++j) {
      faces.emplace_back(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1));
      faces.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i + 1, j));
    }
  for (int j = 0; j < m; ++j)
    faces.emplace_back(base + count - 1, ring(n - 1, j), ring(n - 1, j + 1));
  double volume6 = 0;
  for (const auto& f : faces) {
    const Eigen::Vector3d a = mesh.vertices.row(f[0]).cast<double>().transpose();
    const Eigen::Vector3d b = mesh.vertices.row(f[1]).cast<double>().transpose();
    const Eigen::Vector3d c = mesh.vertices.row(f[2]).cast<double>().transpose();
    volume6 += a.dot(b.cross(c));
  }
  const Eigen::Index first = mesh.faces.rows();
  mesh.faces.conservativeResize(first + static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    Eigen::Vector3i f = faces[k];
    if (volume6 < 0) std::swap(f[1], f[2]);
    mesh.faces.row(first + static_cast<Eigen::Index>(k)) = f.transpose();
  }
}

// Splits each segment of a profile into pieces no longer than `max_len` metres.
std::vector<Eigen::Vector2d> densify(const std::vector<Eigen::Vector2d>& profile, double max_len) {
  std::vector<Eigen::Vector2d> out{profile.front()};
  for (std::size_t i = 1; i < profile.size(); ++i) {
    const Eigen::Vector2d a = profile[i - 1], b = profile[i];
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_len)));
    for (int k = 1; k <= pieces; ++k)
      out.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  return out;
}

// The surface of revolution about the y axis of a profile of (radius, y) points, metres, that
// starts and ends on the axis (radius 0) and is off it in between.
Part revolve(const std::vector<Eigen::Vector2d>& coarse) {
  const std::vector<Eigen::Vector2d> profile = densify(coarse, 0.01);
  Part p;
  p.first_pole = Eigen::Vector3d(0, profile.front().y(), 0);
  p.last_pole = Eigen::Vector3d(0, profile.back().y(), 0);
  for (std::size_t i = 1; i + 1 < profile.size(); ++i) {
    std::vector<Eigen::Vector3d> ring(kSegments);
    for (int j = 0; j < kSegments; ++j) {
      const double t = 2 * kPi * j / kSegments;
      ring[j] = Eigen::Vector3d(profile[i].x() * std::cos(t), profile[i].y(),
                                profile[i].x() * std::sin(t));
    }
    p.rings.push_back(std::move(ring));
  }
  return p;
}

// sign(x) |x|^e
double signed_pow(double x, double e) { return std::copysign(std::pow(std::abs(x), e), x); }

// A superquadric centred on the origin: half-extents (x, y, z), metres; `vertical` the exponent
// of the latitude (y), `around` of the longitude (1: an ellipsoid; towards 0: a box).
Part superquadric(const Eigen::Vector3d& half, double vertical, double around, int rings = 32) {
  Part p;
  p.first_pole = Eigen::Vector3d(0, -half.y(), 0);
  p.last_pole = Eigen::Vector3d(0, half.y(), 0);
  for (int i = 1; i < rings; ++i) {
    const double eta = -kPi / 2 + kPi * i / rings;
    std::vector<Eigen::Vector3d> ring(kSegments);
    for (int j = 0; j < kSegments; ++j) {
      const double w = 2 * kPi * j / kSegments;
      const double c = signed_pow(std::cos(eta), vertical);
      ring[j] = Eigen::Vector3d(half.x() * c * signed_pow(std::cos(w), around),
                                half.y() * signed_pow(std::sin(eta), vertical),
                                half.z() * c * signed_pow(std::sin(w), around));
    }
    p.rings.push_back(std::move(ring));
  }
  return p;
}

// A tube swept along a planar centreline c(s), s in [0, 1], in the plane normal to `normal`,
// with radius r(length from the nearer end, metres), closed to points at c(0) and c(1). Rings are
// spaced more closely towards the ends (s = (1 - cos(pi i / n)) / 2).
Part tube(const std::function<Eigen::Vector3d(double)>& centre,
          const std::function<double(double)>& radius, const Eigen::Vector3d& normal,
          int rings = 48) {
  std::vector<double> s(rings + 1), length(rings + 1, 0.0);
  for (int i = 0; i <= rings; ++i) s[i] = 0.5 * (1 - std::cos(kPi * i / rings));
  for (int i = 1; i <= rings; ++i)
    length[i] = length[i - 1] + (centre(s[i]) - centre(s[i - 1])).norm();
  Part p;
  p.first_pole = centre(0);
  p.last_pole = centre(1);
  for (int i = 1; i < rings; ++i) {
    const double h = 1e-4;
    const Eigen::Vector3d tangent =
        (centre(std::min(1.0, s[i] + h)) - centre(std::max(0.0, s[i] - h))).normalized();
    const Eigen::Vector3d across = normal.cross(tangent).normalized();
    const double r = radius(std::min(length[i], length[rings] - length[i]));
    std::vector<Eigen::Vector3d> ring(kSegments);
    for (int j = 0; j < kSegments; ++j) {
      const double t = 2 * kPi * j / kSegments;
      ring[j] = centre(s[i]) + r * (std::cos(t) * across + std::sin(t) * normal);
    }
    p.rings.push_back(std::move(ring));
  }
  return p;
}

ObjectMesh mug(Draw& d) {
  const double r = d(0.035, 0.045), h = d(0.08, 0.105), wall = d(0.003, 0.006),
               base = d(0.005, 0.01);
  const double tube_r = d(0.005, 0.008), reach = d(0.022, 0.032), span = d(0.5, 0.7) * h;
  ObjectMesh m;
  append(m, revolve({{0, 0},
                     {r - 0.002, 0},
                     {r, 0.002},
                     {r, h},
                     {r - wall, h},
                     {r - wall, base},
                     {0, base}}));
  // The handle: a C from mid-wall out to reach beyond it and back, leaving the wall
  // horizontally (cos^0.5), its ends narrowing to points inside the wall.
  const double mid_wall = r - wall / 2, centre_y = 0.55 * h;
  append(m,
         tube(
             [&](double s) {
               const double t = -kPi / 2 + kPi * s;
               return Eigen::Vector3d(
                   mid_wall + (r - mid_wall + reach) * std::sqrt(std::max(0.0, std::cos(t))),
                   centre_y + span / 2 * std::sin(t), 0);
             },
             [&](double from_end) { return tube_r * std::min(1.0, std::sqrt(from_end / tube_r)); },
             Eigen::Vector3d::UnitZ()));
  return m;
}

ObjectMesh cup(Draw& d) {
  const double top = d(0.035, 0.045), bottom = d(0.6, 0.85) * top, h = d(0.08, 0.12),
               wall = d(0.002, 0.004), base = d(0.004, 0.008);
  const double inner_bottom = bottom + (top - bottom) * base / h - wall;
  ObjectMesh m;
  append(m, revolve({{0, 0},
                     {bottom - 0.002, 0},
                     {bottom, 0.002},
                     {top, h},
                     {top - wall, h},
                     {inner_bottom, base},
                     {0, base}}));
  return m;
}

ObjectMesh bottle(Draw& d) {
  const double r = d(0.03, 0.045), h = d(0.18, 0.30), shoulder = d(0.55, 0.75) * h,
               neck = d(0.011, 0.016);
  std::vector<Eigen::Vector2d> p{{0, 0}, {r - 0.004, 0}, {r, 0.004}, {r, shoulder}};
  const double neck_y = shoulder + 0.6 * (h - shoulder);
  for (int k = 1; k <= 8; ++k) {  // the shoulder: a cosine blend from the body to the neck
    const double u = k / 8.0, blend = 0.5 * (1 - std::cos(kPi * u));
    p.emplace_back(r + (neck - r) * blend, shoulder + (neck_y - shoulder) * u);
  }
  p.insert(p.end(), {{neck, h - 0.003}, {neck - 0.003, h}, {0, h}});
  ObjectMesh m;
  append(m, revolve(p));
  return m;
}

ObjectMesh can(Draw& d) {
  const double r = d(0.026, 0.034), h = d(0.09, 0.17), bevel = d(0.002, 0.004);
  ObjectMesh m;
  append(m, revolve({{0, 0}, {r - bevel, 0}, {r, bevel}, {r, h - bevel}, {r - bevel, h}, {0, h}}));
  return m;
}

ObjectMesh bowl(Draw& d) {
  const double rim = d(0.06, 0.10), depth = d(0.04, 0.08), wall = d(0.003, 0.006),
               foot = d(0.4, 0.6) * rim;
  std::vector<Eigen::Vector2d> p{{0, 0}};
  for (int k = 0; k <= 12; ++k) {  // the outside, an elliptic quarter from the foot to the rim
    const double phi = kPi / 2 * k / 12;
    p.emplace_back(foot + (rim - foot) * std::sin(phi), depth * (1 - std::cos(phi)));
  }
  for (int k = 12; k >= 0; --k) {  // the inside, the outside moved in and up by the wall
    const double phi = kPi / 2 * k / 12;
    p.emplace_back(foot - wall + (rim - foot) * std::sin(phi),
                   wall + (depth - wall) * (1 - std::cos(phi)));
  }
  p.emplace_back(0, wall);
  ObjectMesh m;
  append(m, revolve(p));
  return m;
}

ObjectMesh plate(Draw& d) {
  const double r = d(0.09, 0.14), rim = d(0.015, 0.03), thick = d(0.003, 0.006),
               flat = d(0.55, 0.7) * r;
  ObjectMesh m;
  append(m,
         revolve({{0, 0}, {flat, 0}, {r, rim}, {r - 1.5 * thick, rim}, {flat, thick}, {0, thick}}));
  return m;
}

// A superquadric of sides drawn from [lo, hi] along x, y, z, in that order (one statement each:
// the order of a constructor's arguments' evaluation is unspecified).
ObjectMesh rounded_box(Draw& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       double vertical, double around) {
  Eigen::Vector3d size;
  for (int a = 0; a < 3; ++a) size[a] = d(lo[a], hi[a]);
  ObjectMesh m;
  append(m, superquadric(size / 2, vertical, around));
  return m;
}

ObjectMesh box(Draw& d) {
  const Eigen::Vector3d lo(0.08, 0.05, 0.08), hi(0.30, 0.20, 0.30);
  Eigen::Vector3d size;
  for (int a = 0; a < 3; ++a) size[a] = d(lo[a], hi[a]);
  const double e = d(0.15, 0.3);
  ObjectMesh m;
  append(m, superquadric(size / 2, e, e));
  return m;
}

ObjectMesh book(Draw& d) {
  return rounded_box(d, {0.13, 0.01, 0.18}, {0.22, 0.05, 0.30}, 0.12, 0.12);
}

ObjectMesh phone(Draw& d) {
  return rounded_box(d, {0.065, 0.007, 0.14}, {0.08, 0.01, 0.17}, 0.25, 0.3);
}

ObjectMesh remote(Draw& d) {
  return rounded_box(d, {0.04, 0.015, 0.15}, {0.055, 0.025, 0.22}, 0.5, 0.35);
}

ObjectMesh ball(Draw& d) {
  const double r = d(0.03, 0.12);
  ObjectMesh m;
  append(m, superquadric(Eigen::Vector3d::Constant(r), 1, 1));
  return m;
}

ObjectMesh apple(Draw& d) {
  const double r = d(0.035, 0.045), height = d(0.85, 1.0), dimple = d(0.1, 0.2);
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k <= 32; ++k) {  // polar angle from the bottom; a dimple at each pole
    const double phi = kPi * k / 32;
    const double rho = r * (1 - dimple * (std::exp(-std::pow(phi / 0.5, 2)) +
                                          std::exp(-std::pow((kPi - phi) / 0.5, 2))));
    p.emplace_back(k == 0 || k == 32 ? 0.0 : rho * std::sin(phi), -height * rho * std::cos(phi));
  }
  ObjectMesh m;
  append(m, revolve(p));
  return m;
}

ObjectMesh banana(Draw& d) {
  const double length = d(0.15, 0.22), r = d(0.016, 0.02), bend = d(0.12, 0.2);
  const double angle = length / bend;
  ObjectMesh m;
  append(m, tube(
                [&](double s) {
                  const double a = angle * (s - 0.5);
                  return Eigen::Vector3d(bend * std::sin(a), bend * (1 - std::cos(a)), 0);
                },
                [&](double from_end) {
                  return r * std::sqrt(std::sin(kPi * std::min(0.5, from_end / length)));
                },
                Eigen::Vector3d::UnitZ()));
  return m;
}

ObjectMesh knife(Draw& d) {
  const double blade_l = d(0.10, 0.20), blade_h = d(0.015, 0.035), blade_t = d(0.002, 0.003);
  const double handle_l = d(0.09, 0.12), handle_t = d(0.01, 0.013);
  ObjectMesh m;
  Part handle = superquadric({handle_l / 2, handle_t / 2, 0.75 * handle_t}, 0.5, 0.4);
  handle.translate({-handle_l / 2, 0, 0});
  append(m, handle);
  Part blade = superquadric({blade_l / 2, blade_t / 2, blade_h / 2}, 0.3, 0.5);
  blade.translate({blade_l / 2 - 0.01, 0, 0});  // its heel 1 cm inside the handle
  append(m, blade);
  return m;
}

ObjectMesh spoon(Draw& d) {
  const double length = d(0.14, 0.20), bowl_l = d(0.04, 0.06), bowl_w = d(0.018, 0.025),
               handle_w = d(0.005, 0.008), handle_t = d(0.003, 0.005);
  const double bowl_depth = 0.4 * bowl_w;
  const double handle_l = length - bowl_l + 0.005;  // 5 mm into the bowl
  ObjectMesh m;
  Part handle = superquadric({handle_l / 2, handle_t / 2, handle_w}, 0.5, 0.3);
  handle.translate({-length / 2 + handle_l / 2, 0, 0});
  append(m, handle);
  Part head = superquadric({bowl_l / 2, bowl_depth / 2, bowl_w}, 1, 1);
  head.translate({length / 2 - bowl_l / 2, 0, 0});
  append(m, head);
  return m;
}

ObjectMesh spray_bottle(Draw& d) {
  const double r = d(0.03, 0.04), h = d(0.15, 0.22);
  const double head_l = d(0.05, 0.07), head_h = d(0.03, 0.04), head_w = d(0.025, 0.035);
  const double neck = 0.45 * r;
  std::vector<Eigen::Vector2d> p{{0, 0}, {r - 0.004, 0}, {r, 0.004}, {r, 0.8 * h}};
  for (int k = 1; k <= 6; ++k) {
    const double u = k / 6.0, blend = 0.5 * (1 - std::cos(kPi * u));
    p.emplace_back(r + (neck - r) * blend, 0.8 * h + 0.1 * h * u);
  }
  p.insert(p.end(), {{neck, h}, {0, h}});
  ObjectMesh m;
  append(m, revolve(p));
  Part head = superquadric({head_l / 2, head_h / 2, head_w / 2}, 0.3, 0.3);
  head.translate({head_l / 2 - neck, h + head_h / 2 - 0.005, 0});  // 5 mm over the neck's top
  append(m, head);
  return m;
}

using Maker = ObjectMesh (*)(Draw&);
struct Category {
  const char* name;
  Maker make;
};
constexpr Category kCategories[] = {
    {"mug", mug},       {"cup", cup},       {"bottle", bottle}, {"can", can},
    {"bowl", bowl},     {"plate", plate},   {"box", box},       {"book", book},
    {"phone", phone},   {"remote", remote}, {"ball", ball},     {"apple", apple},
    {"banana", banana}, {"knife", knife},   {"spoon", spoon},   {"spray_bottle", spray_bottle}};

}  // namespace

const std::vector<std::string>& everyday_categories() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Category& c : kCategories) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

ObjectMesh make_everyday_object(const std::string& category, std::uint64_t seed) {
  for (const Category& c : kCategories) {
    if (category != c.name) continue;
    Draw draw(seed);
    ObjectMesh m = c.make(draw);
    // Rest on y = 0, centred on the y axis.
    const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff(),
                             hi = m.vertices.colwise().maxCoeff();
    const Eigen::RowVector3f shift(-(lo.x() + hi.x()) / 2, -lo.y(), -(lo.z() + hi.z()) / 2);
    m.vertices.rowwise() += shift;
    m.colors.resize(0, 3);
    return m;
  }
  std::string known;
  for (const std::string& n : everyday_categories()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no everyday object category '" + category + "' (" + known + ")");
}

std::uint64_t everyday_instance_seed(std::uint64_t run_seed, const std::string& key) {
  // FNV-1a over the key, then splitmix64's finaliser over it and the run seed.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  std::uint64_t z = h ^ (run_seed + 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

System make_everyday_object_system(std::uint64_t run_seed) {
  System s = make_system("everyday_object", [run_seed](const SourceFile& src, ObjectMesh& mesh) {
    mesh = make_everyday_object(src.category, everyday_instance_seed(run_seed, src.key));
  });
  s.version = "1";
  s.settings = {{"seed", run_seed}};
  return s;
}

}  // namespace freehoi
