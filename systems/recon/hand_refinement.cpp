#include "systems/recon/hand_refinement.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "systems/eval/metrics.hpp"
#include "systems/mesh/solid_grid.hpp"
#include "systems/mesh/vertex_normals.hpp"
#include "systems/recon/soft_silhouette.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {

PushOutReport push_out_in_image(const HandRefinementInputs& in, ManoParams& hand,
                                const HandRefinementSettings& settings, int extra_passes,
                                double growth, double max_depth_m) {
  if (!in.object) throw std::invalid_argument("push_out_in_image: no object mesh");
  HandRefinementSettings pass = settings;
  PushOutReport r;
  for (;;) {
    refine_hand_in_image(in, hand, pass);
    ++r.passes;
    r.depth_m = penetration_depth_cm(pose_hand(*in.model, hand).vertices, *in.object) * 0.01;
    if (r.depth_m <= max_depth_m || r.passes > extra_passes) return r;
    pass.physics.penetration *= growth;
  }
}

PointsXd contact_zone(const PinholeCamera& cam, const cv::Mat& hand, const cv::Mat& inpaint,
                      const cv::Mat& depth, int stride) {
  std::vector<Eigen::RowVector3d> pts;
  for (int y = 0; y < hand.rows; y += stride)
    for (int x = 0; x < hand.cols; x += stride) {
      if (!hand.at<std::uint8_t>(y, x) || !inpaint.at<std::uint8_t>(y, x)) continue;
      const float z = depth.at<float>(y, x);
      if (z <= 0) continue;
      pts.emplace_back((x - cam.cx) * z / cam.fx, (y - cam.cy) * z / cam.fy, z);
    }
  PointsXd out(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = pts[i];
  return out;
}

namespace {

struct Terms {
  double total = 0, mask_iou = 0, penetration = 0;
  HandParameterVector gradient = HandParameterVector::Zero();
};

struct MaskTarget {
  cv::Mat target;  // calibrated_target of the hand mask
  double sigma = 1;
};

Terms evaluate(const HandRefinementInputs& in, const HandRefinementSettings& s,
               const HandParameterVector& x, const MeshDistance* surface, const InsideTest* inside,
               const MaskTarget& mt, bool with_gradient, bool report_iou) {
  const HandModel& model = *in.model;
  const Eigen::Index nv = model.num_vertices();
  PointsXd V(nv, 3);
  Keypoints21d K;
  pose_hand_d(model, x.data(), x.data() + 10, x.data() + 55, x.data() + 58, V.data(), K.data());
  PointsXd gV = PointsXd::Zero(nv, 3);
  Keypoints21d gK = Keypoints21d::Zero();
  Terms t;
  const PinholeCamera& c = in.camera;
  // L_mask^H: the hand's surface splatted (vertices and four points per face, so the union has
  // no holes where the hand is near the camera), points behind the object left out.
  {
    const FacesXi& F = model.faces;
    static constexpr double kBary[4][3] = {{1 / 3.0, 1 / 3.0, 1 / 3.0},
                                           {2 / 3.0, 1 / 6.0, 1 / 6.0},
                                           {1 / 6.0, 2 / 3.0, 1 / 6.0},
                                           {1 / 6.0, 1 / 6.0, 2 / 3.0}};
    const Eigen::Index ns = nv + 4 * F.rows();
    auto point = [&](Eigen::Index k) -> Eigen::Vector3d {
      if (k < nv) return V.row(k).transpose();
      const Eigen::Index f = (k - nv) / 4;
      const double* b = kBary[(k - nv) % 4];
      return b[0] * V.row(F(f, 0)).transpose() + b[1] * V.row(F(f, 1)).transpose() +
             b[2] * V.row(F(f, 2)).transpose();
    };
    std::vector<Eigen::Index> seen;
    std::vector<Eigen::Vector3d> P;
    for (Eigen::Index k = 0; k < ns; ++k) {
      const Eigen::Vector3d p = point(k);
      if (p.z() <= 1e-4) continue;
      const int ix = static_cast<int>(std::lround(c.fx * p.x() / p.z() + c.cx));
      const int iy = static_cast<int>(std::lround(c.fy * p.y() / p.z() + c.cy));
      if (in.object_depth && ix >= 0 && iy >= 0 && ix < in.object_depth->cols &&
          iy < in.object_depth->rows) {
        const float zo = in.object_depth->at<float>(iy, ix);
        if (zo > 0 && p.z() > zo) continue;  // behind the object
      }
      seen.push_back(k);
      P.push_back(p);
    }
    // L_depth^H. The vertices come first among the splatted points (k < nv). Visibility from
    // the hand's own depth render (a splat leaves pixels uncovered, where a vertex on the far
    // side of a finger would count as seen and pull the hand towards the camera).
    if (in.depth && s.depth_weight > 0) {
      const PointsXf Vf = V.cast<float>();
      RenderMesh rm;
      rm.vertices = &Vf;
      rm.faces = &F;
      RenderSettings rs;
      rs.shade = false;
      const cv::Mat front = render(c, {rm}, rs).depth;
      // Either orientation: a vertex seen at a grazing angle lies on the rim, where the map's
      // pixel centre sees the surface in front of it.
      const PointsXd N = area_weighted_vertex_normals(V, F);
      std::vector<std::pair<Eigen::Index, double>> residuals;  // vertex, v_z - D (metres)
      for (std::size_t k = 0; k < seen.size() && seen[k] < nv; ++k) {
        const int x = static_cast<int>(std::lround(c.fx * P[k].x() / P[k].z() + c.cx));
        const int y = static_cast<int>(std::lround(c.fy * P[k].y() / P[k].z() + c.cy));
        if (x < 0 || y < 0 || x >= in.hand_mask->cols || y >= in.hand_mask->rows ||
            !in.hand_mask->at<std::uint8_t>(y, x))
          continue;
        const double nn = N.row(seen[k]).norm();
        if (std::abs(N.row(seen[k]).dot(P[k].transpose())) < s.depth_min_facing * nn * P[k].norm())
          continue;
        const double d = in.depth->at<float>(y, x);
        const float zf = front.at<float>(y, x);
        if (d <= 0 || zf <= 0 || P[k].z() > zf + s.depth_visible_m) continue;
        const double r = P[k].z() - d;
        if (std::abs(r) <= s.depth_outlier_m) residuals.emplace_back(seen[k], r);
      }
      const double n = static_cast<double>(residuals.size());
      for (const auto& [id, r] : residuals) {
        t.total += s.depth_weight * r * r / n;
        if (with_gradient) gV(id, 2) += s.depth_weight * 2 * r / n;
      }
    }
    Points2d u(static_cast<Eigen::Index>(seen.size()), 2);
    for (std::size_t k = 0; k < seen.size(); ++k) {
      u(static_cast<Eigen::Index>(k), 0) = c.fx * P[k].x() / P[k].z() + c.cx;
      u(static_cast<Eigen::Index>(k), 1) = c.fy * P[k].y() / P[k].z() + c.cy;
    }
    Points2d gu;
    const cv::Rect whole(0, 0, in.hand_mask->cols, in.hand_mask->rows);
    const cv::Mat* ignore = in.object_depth ? nullptr : in.unknown;
    const double lm = soft_coverage_loss(u, mt.target, whole, {mt.sigma, 0.9},
                                         with_gradient ? &gu : nullptr, ignore);
    if (report_iou)  // reported only: the loss is the coverage
      t.mask_iou = 1 - soft_iou_loss(u, mt.target, whole, {mt.sigma, 0.9}, nullptr, ignore);
    t.total += s.mask_weight * lm;
    if (with_gradient)
      for (std::size_t k = 0; k < seen.size(); ++k) {
        const Eigen::Vector3d& p = P[k];
        const double z = p.z();
        Eigen::Matrix<double, 2, 3> J;
        J << c.fx / z, 0, -c.fx * p.x() / (z * z), 0, c.fy / z, -c.fy * p.y() / (z * z);
        const Eigen::RowVector3d g = s.mask_weight * gu.row(static_cast<Eigen::Index>(k)) * J;
        const Eigen::Index id = seen[k];
        if (id < nv) {
          gV.row(id) += g;
        } else {
          const Eigen::Index f = (id - nv) / 4;
          const double* b = kBary[(id - nv) % 4];
          for (int q = 0; q < 3; ++q) gV.row(F(f, q)) += b[q] * g;
        }
      }
  }
  // L_j2d.
  if (in.keypoints && s.j2d_weight > 0) {
    const Keypoints2d& k2 = in.keypoints->keypoints;
    const Eigen::RowVector2d lo = k2.colwise().minCoeff(), hi = k2.colwise().maxCoeff();
    const double scale2 = std::max((hi - lo).squaredNorm(), 1.0);
    double wsum = 0;
    for (int i = 0; i < 21; ++i) wsum += in.keypoints->confidence[static_cast<std::size_t>(i)];
    if (wsum > 0)
      for (int i = 0; i < 21; ++i) {
        const double w = in.keypoints->confidence[static_cast<std::size_t>(i)] / wsum;
        const double z = K(i, 2);
        if (w <= 0 || z <= 1e-4) continue;
        const Eigen::Vector2d p(c.fx * K(i, 0) / z + c.cx, c.fy * K(i, 1) / z + c.cy);
        const Eigen::Vector2d e = p - k2.row(i).transpose();
        t.total += s.j2d_weight * w * e.squaredNorm() / scale2;
        if (with_gradient) {
          Eigen::Matrix<double, 2, 3> J;
          J << c.fx / z, 0, -c.fx * K(i, 0) / (z * z), 0, c.fy / z, -c.fy * K(i, 1) / (z * z);
          gK.row(i) += s.j2d_weight * w * 2 * e.transpose() * J / scale2;
        }
      }
  }
  // L_icp: each zone point to its nearest hand vertex.
  if (in.contact_zone.rows() > 0 && s.icp_weight > 0) {
    const double nz = static_cast<double>(in.contact_zone.rows());
    for (Eigen::Index p = 0; p < in.contact_zone.rows(); ++p) {
      Eigen::Index best = 0;
      (V.rowwise() - in.contact_zone.row(p)).rowwise().squaredNorm().minCoeff(&best);
      const Eigen::RowVector3d d = V.row(best) - in.contact_zone.row(p);
      t.total += s.icp_weight * d.squaredNorm() / nz;
      if (with_gradient) gV.row(best) += s.icp_weight * 2 * d / nz;
    }
  }
  // L_prior: the finger pose is x's segment 10..54 (pack_hand_parameters).
  if (in.pose_prior && s.pose_prior_weight > 0)
    for (int i = 0; i < 45; ++i) {
      const double d = x[10 + i] - in.pose_prior->hand_pose[static_cast<std::size_t>(i)];
      t.total += s.pose_prior_weight * d * d / 15;
      if (with_gradient) t.gradient[10 + i] += s.pose_prior_weight * 2 * d / 15;
    }
  // L_phy.
  if (surface && in.physics) {
    HoiScene scene;
    scene.object_surface = surface;
    scene.object_inside = inside;
    scene.object_points = in.object_points;
    const RefinementLoss phy =
        refinement_loss(model, *in.physics, x, scene, s.physics, with_gradient);
    t.total += phy.total;
    t.penetration = phy.penetration;
    if (with_gradient) t.gradient += phy.gradient;
  }
  if (with_gradient) {
    Eigen::VectorXd g(3 * nv + 63);
    g.head(3 * nv) = Eigen::Map<const Eigen::VectorXd>(gV.data(), 3 * nv);
    g.tail(63) = Eigen::Map<const Eigen::VectorXd>(gK.data(), 63);
    t.gradient += hand_jacobian(model, x).transpose() * g;
  }
  return t;
}

}  // namespace

HandRefinementReport refine_hand_in_image(const HandRefinementInputs& in, ManoParams& hand,
                                          const HandRefinementSettings& s) {
  if (!in.model || !in.hand_mask)
    throw std::invalid_argument("hand refinement: no model or hand mask");
  if (in.object && !in.physics)
    throw std::invalid_argument("hand refinement: an object needs the hand's physics");
  if (in.depth && (in.depth->type() != CV_32F || in.depth->size() != in.hand_mask->size()))
    throw std::invalid_argument("hand refinement: the depth map is not CV_32F of the mask's size");
  std::unique_ptr<MeshDistance> surface;
  std::unique_ptr<InsideTest> inside;
  if (in.object && in.object->faces.rows() > 0) {
    surface = std::make_unique<MeshDistance>(in.object->vertices.cast<double>(), in.object->faces);
    inside = std::make_unique<InsideTest>(in.object->vertices, in.object->faces);
  }
  MaskTarget mt;
  {
    const double area = std::max(1, cv::countNonZero(*in.hand_mask));
    const double points =
        static_cast<double>(in.model->num_vertices() + 4 * in.model->faces.rows());
    const double spacing = std::sqrt(area / (0.5 * points));
    mt.sigma = std::clamp(0.8 * spacing, 0.6, 4.0);
    mt.target = calibrated_target(*in.hand_mask, splat_edge_bias({mt.sigma, 0.9}, spacing));
  }
  HandParameterVector x = pack_hand_parameters(hand), best = x;
  HandParameterVector step = HandParameterVector::Zero();
  step.segment<48>(10).setConstant(s.step_rad);
  step.tail<3>().setConstant(s.step_m);
  HandParameterVector m = HandParameterVector::Zero(), v = m;
  constexpr double b1 = 0.9, b2 = 0.999, eps = 1e-12;
  HandRefinementReport r;
  double best_loss = 1e300;
  for (int it = 0; it <= s.iterations; ++it) {
    const bool last = it == s.iterations;
    const Terms T = evaluate(in, s, x, surface.get(), inside.get(), mt, !last, it == 0);
    if (it == 0) r.initial_loss = T.total, r.initial_mask_iou = T.mask_iou;
    if (T.total < best_loss) {
      best_loss = T.total, best = x;
      r.final_penetration = T.penetration;
    }
    if (last) break;
    m = b1 * m + (1 - b1) * T.gradient;
    v = b2 * v + (1 - b2) * T.gradient.cwiseProduct(T.gradient);
    const double tt = it + 1, decay = 1.0 - 0.9 * it / std::max(1, s.iterations - 1);
    x -= decay *
         step.cwiseProduct(
             (m / (1 - std::pow(b1, tt)))
                 .cwiseQuotient(((v / (1 - std::pow(b2, tt))).array().sqrt() + eps).matrix()));
    r.iterations = it + 1;
  }
  r.final_loss = best_loss;
  r.final_mask_iou = evaluate(in, s, best, surface.get(), inside.get(), mt, false, true).mask_iou;
  hand = unpack_hand_parameters(best, static_cast<HandSide>(hand.side));
  return r;
}

}  // namespace freehoi
