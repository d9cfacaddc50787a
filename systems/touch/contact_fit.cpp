#include "systems/touch/contact_fit.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>
#include <string>

namespace freehoi {
namespace {

using Tree = nanoflann::KDTreeEigenMatrixAdaptor<PointsXd, 3, nanoflann::metric_L2_Simple>;

PointsXd rows_where(const PointsXd& all, const std::vector<std::uint8_t>& mask, bool& any) {
  Eigen::Index n = 0;
  for (auto m : mask) n += m != 0;
  any = n > 0;
  if (!any) return all;
  PointsXd out(n, 3);
  for (Eigen::Index i = 0, k = 0; i < all.rows(); ++i)
    if (mask[static_cast<std::size_t>(i)]) out.row(k++) = all.row(i);
  return out;
}

// The start rotations: the 24 proper rotations that map the coordinate axes onto themselves,
// each also turned by 45 degrees about x, y and z (96: no rotation is more than about 40
// degrees from one of them, within ICP's reach on a hand's contact patch).
std::vector<Eigen::Matrix3d> start_rotations() {
  std::vector<Eigen::Matrix3d> cube;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) r(i, p[i]) = (signs >> i) & 1 ? -1.0 : 1.0;
      if (r.determinant() > 0) cube.push_back(r);
    }
  const double quarter = std::acos(-1.0) / 4;
  const Eigen::Matrix3d turns[4] = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(quarter, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::AngleAxisd(quarter, Eigen::Vector3d::UnitY()).toRotationMatrix(),
      Eigen::AngleAxisd(quarter, Eigen::Vector3d::UnitZ()).toRotationMatrix()};
  std::vector<Eigen::Matrix3d> out;
  for (const auto& c : cube)
    for (const auto& t : turns) out.push_back(c * t);
  return out;
}

}  // namespace

ContactFit fit_hand_to_contacts(const HandModel& model, const PointsXd& object_m,
                                const std::vector<std::uint8_t>& object_contact,
                                const std::vector<std::uint8_t>& hand_contact, int icp_iterations) {
  const PointsXd& rest = model.v_template;
  if (object_m.rows() == 0 || rest.rows() == 0)
    throw std::invalid_argument("fit_hand_to_contacts: no object points or no hand vertices");
  if (static_cast<Eigen::Index>(object_contact.size()) != object_m.rows() ||
      static_cast<Eigen::Index>(hand_contact.size()) != rest.rows())
    throw std::invalid_argument(
        "fit_hand_to_contacts: contact maps of " + std::to_string(object_contact.size()) + " and " +
        std::to_string(hand_contact.size()) + " values for " + std::to_string(object_m.rows()) +
        " points and " + std::to_string(rest.rows()) + " vertices");
  ContactFit fit;
  const PointsXd hand = rows_where(rest, hand_contact, fit.hand_contacts);
  const PointsXd object = rows_where(object_m, object_contact, fit.object_contacts);
  Tree tree(3, std::cref(object), 10);
  const Eigen::RowVector3d hc = hand.colwise().mean(), oc = object.colwise().mean();

  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d best_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d best_t = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd src(3, hand.rows()), dst(3, hand.rows());
  for (const Eigen::Matrix3d& start : start_rotations()) {
    Eigen::Matrix3d r = start;
    Eigen::Vector3d t = oc.transpose() - r * hc.transpose();
    double score = 0;
    for (int it = 0; it <= icp_iterations; ++it) {
      score = 0;
      for (Eigen::Index i = 0; i < hand.rows(); ++i) {
        const Eigen::Vector3d p = r * hand.row(i).transpose() + t;
        Eigen::Index j = 0;  // the adaptor's index type
        double d2 = 0;
        tree.index->knnSearch(p.data(), 1, &j, &d2);
        src.col(i) = hand.row(i).transpose();
        dst.col(i) = object.row(j).transpose();
        score += std::sqrt(d2);
      }
      score /= static_cast<double>(hand.rows());
      if (it == icp_iterations) break;
      const Eigen::Matrix4d m = Eigen::umeyama(src, dst, false);
      r = m.topLeftCorner<3, 3>();
      t = m.topRightCorner<3, 1>();
    }
    if (score < best) best = score, best_r = r, best_t = t;
  }

  fit.mean_distance_m = best;
  fit.hand.side = static_cast<std::uint8_t>(model.side);
  const Eigen::AngleAxisd aa(best_r);
  const Eigen::Vector3d rot = aa.angle() * aa.axis();
  for (int k = 0; k < 3; ++k)
    fit.hand.global_rot[static_cast<std::size_t>(k)] = static_cast<float>(rot[k]);
  // transl: the forward with this rotation and no translation, then the offset to R v + t
  // (the same for every vertex: the rest pose moves rigidly).
  const HandPose posed = pose_hand(model, fit.hand);
  const Eigen::Vector3d v0 = posed.vertices.row(0).cast<double>().transpose();
  const Eigen::Vector3d want = best_r * rest.row(0).transpose() + best_t;
  for (int k = 0; k < 3; ++k)
    fit.hand.transl[static_cast<std::size_t>(k)] = static_cast<float>(want[k] - v0[k]);
  return fit;
}

}  // namespace freehoi
