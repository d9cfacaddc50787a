#include "systems/recon/camera_alignment.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "systems/render/rasterizer.hpp"

namespace freehoi {

ObjectPose initial_pose(const PointsXd& points, const Eigen::Matrix3d& R, const cv::Mat& mask,
                        double focal_px) {
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) throw std::invalid_argument("initial_pose: empty mask");
  ObjectPose p;
  p.R = R;
  p.focal_px = focal_px;
  p.cx = 0.5 * (mask.cols - 1);
  p.cy = 0.5 * (mask.rows - 1);
  // At depth z, the points' extent projects to f * extent / z.
  const PointsXd rc = points * R.transpose();
  const Eigen::RowVector3d lo = rc.colwise().minCoeff(), hi = rc.colwise().maxCoeff();
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double pixels = std::max(box.width, box.height);
  const double z = focal_px * extent / pixels;
  const Eigen::RowVector3d mid = 0.5 * (lo + hi);
  const double u = box.x + 0.5 * box.width, v = box.y + 0.5 * box.height;
  p.t = Eigen::Vector3d((u - p.cx) * z / focal_px - mid.x(), (v - p.cy) * z / focal_px - mid.y(),
                        z - mid.z());
  return p;
}

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Bilinear sample of channel c (0..1) at (x, y), with its exact derivatives (dI/dx, dI/dy) inside
// the cell.
double bilinear(const cv::Mat& img, double x, double y, int c, double* dx = nullptr,
                double* dy = nullptr) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int xx, int yy) {
    xx = std::clamp(xx, 0, img.cols - 1), yy = std::clamp(yy, 0, img.rows - 1);
    return img.at<cv::Vec3b>(yy, xx)[c] / 255.0;
  };
  const double i00 = at(x0, y0), i10 = at(x0 + 1, y0), i01 = at(x0, y0 + 1),
               i11 = at(x0 + 1, y0 + 1);
  if (dx) *dx = (1 - fy) * (i10 - i00) + fy * (i11 - i01);
  if (dy) *dy = (1 - fx) * (i01 - i00) + fx * (i11 - i10);
  return (1 - fy) * ((1 - fx) * i00 + fx * i10) + fy * ((1 - fx) * i01 + fx * i11);
}

// Bilinear sample of a CV_32F depth map (metres) at (x, y) with its derivatives; 0 where any
// of the four pixels has no depth (<= 0) or lies outside the image.
double bilinear_depth(const cv::Mat& D, double x, double y, double* dx, double* dy) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= D.cols || y0 + 1 >= D.rows) return 0;
  const double fx = x - x0, fy = y - y0;
  const double i00 = D.at<float>(y0, x0), i10 = D.at<float>(y0, x0 + 1),
               i01 = D.at<float>(y0 + 1, x0), i11 = D.at<float>(y0 + 1, x0 + 1);
  if (i00 <= 0 || i10 <= 0 || i01 <= 0 || i11 <= 0) return 0;
  *dx = (1 - fy) * (i10 - i00) + fy * (i11 - i01);
  *dy = (1 - fx) * (i01 - i00) + fx * (i11 - i10);
  return (1 - fy) * ((1 - fx) * i00 + fx * i10) + fy * ((1 - fx) * i01 + fx * i11);
}

// Camera-frame points (N, 3) to pixels; points at or behind the camera are held at z = 1e-6.
Points2d project(const PointsXd& X, const ObjectPose& pose) {
  Points2d u(X.rows(), 2);
  for (Eigen::Index k = 0; k < X.rows(); ++k) {
    const double z = std::max(X(k, 2), 1e-6);
    u(k, 0) = pose.focal_px * X(k, 0) / z + pose.cx;
    u(k, 1) = pose.focal_px * X(k, 1) / z + pose.cy;
  }
  return u;
}

}  // namespace

double camera_alignment_loss(const PointsXd& c, const AlignmentObservations& obs,
                             const ObjectPose& pose, const CameraAlignmentSettings& s, bool fine,
                             double sigma, Eigen::Matrix<double, 7, 1>* gradient,
                             double* soft_iou_out) {
  const cv::Mat& mask = *obs.mask;
  const Eigen::Index n = c.rows();
  PointsXd X = (c * pose.R.transpose()).rowwise() + pose.t.transpose();
  const Points2d u = project(X, pose);
  std::vector<char> front(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) front[static_cast<std::size_t>(k)] = X(k, 2) > 1e-6;
  // dL/du from every image-space term, and dL/dz from depth.
  Points2d gu = Points2d::Zero(n, 2), g;
  Eigen::VectorXd gz = Eigen::VectorXd::Zero(n);
  const cv::Rect whole(0, 0, mask.cols, mask.rows);
  const double l_mask = soft_iou_loss(u, obs.target ? *obs.target : mask, whole, {sigma, 0.9},
                                      gradient ? &g : nullptr);
  if (gradient) gu += g;
  if (soft_iou_out) *soft_iou_out = 1 - l_mask;
  double L = l_mask;
  if (s.sinkhorn_weight > 0) {
    std::vector<cv::Point> pix;
    cv::findNonZero(mask, pix);
    const std::size_t m =
        std::min<std::size_t>(pix.size(), static_cast<std::size_t>(s.sinkhorn_points));
    const Eigen::Index na = std::min<Eigen::Index>(n, s.sinkhorn_points);
    Points2d a(na, 2), b(static_cast<Eigen::Index>(m), 2);
    std::vector<Eigen::Index> ia(static_cast<std::size_t>(na));
    for (Eigen::Index k = 0; k < na; ++k)
      ia[static_cast<std::size_t>(k)] = k * n / na,
      a.row(k) = u.row(ia[static_cast<std::size_t>(k)]);
    for (std::size_t k = 0; k < m; ++k)
      b.row(static_cast<Eigen::Index>(k)) << pix[k * pix.size() / m].x, pix[k * pix.size() / m].y;
    const double area = std::max<double>(1, static_cast<double>(pix.size()));
    Points2d gs;
    SinkhornPotentials* warm = obs.sinkhorn_warm;
    const bool warm_start = warm && warm->f.size() == a.rows() && warm->g.size() == b.rows();
    const double ls = sinkhorn_loss(a, b, s.sinkhorn_epsilon_px2,
                                    warm_start ? s.sinkhorn_warm_iterations : s.sinkhorn_iterations,
                                    gradient ? &gs : nullptr, warm) /
                      area;
    L += s.sinkhorn_weight * ls;
    if (gradient)
      for (Eigen::Index k = 0; k < na; ++k)
        gu.row(ia[static_cast<std::size_t>(k)]) += s.sinkhorn_weight * gs.row(k) / area;
  }
  if (s.edge_weight > 0) {
    L += s.edge_weight * edge_loss(u, mask.cols, mask.rows, 2, gradient ? &g : nullptr);
    if (gradient) gu += s.edge_weight * g;
  }
  if (fine && s.lambda_fine > 0 && (obs.depth || (obs.image && obs.colours))) {
    // Visible points: nearest in their pixel (within 2 % of the depth), not under the occluder.
    cv::Mat zbuf(mask.rows, mask.cols, CV_64F, cv::Scalar(1e300));
    for (Eigen::Index k = 0; k < n; ++k) {
      const int x = static_cast<int>(std::lround(u(k, 0))),
                y = static_cast<int>(std::lround(u(k, 1)));
      if (!front[static_cast<std::size_t>(k)] || x < 0 || y < 0 || x >= mask.cols || y >= mask.rows)
        continue;
      double& zb = zbuf.at<double>(y, x);
      zb = std::min(zb, X(k, 2));
    }
    std::vector<Eigen::Index> vis;
    for (Eigen::Index k = 0; k < n; ++k) {
      const int x = static_cast<int>(std::lround(u(k, 0))),
                y = static_cast<int>(std::lround(u(k, 1)));
      if (!front[static_cast<std::size_t>(k)] || x < 0 || y < 0 || x >= mask.cols || y >= mask.rows)
        continue;
      if (obs.occluder && obs.occluder->at<std::uint8_t>(y, x)) continue;
      if (X(k, 2) <= zbuf.at<double>(y, x) * 1.02) vis.push_back(k);
    }
    if (obs.depth) {
      // Scale-invariant log depth: the variance of log z_k - log D(u_k) over visible points,
      // D sampled bilinearly (so the term is continuous as the points move).
      struct Sample {
        Eigen::Index k;
        double v, dDx, dDy, D;
      };
      std::vector<Sample> d;
      for (Eigen::Index k : vis) {
        Sample q{k, 0, 0, 0, 0};
        q.D = bilinear_depth(*obs.depth, u(k, 0), u(k, 1), &q.dDx, &q.dDy);
        if (q.D <= 0) continue;
        q.v = std::log(X(k, 2)) - std::log(q.D);
        d.push_back(q);
      }
      if (d.size() > 10) {
        double mean = 0, sq = 0;
        for (const Sample& q : d) mean += q.v, sq += q.v * q.v;
        const double nd = static_cast<double>(d.size());
        mean /= nd;
        L += s.lambda_fine * (sq / nd - mean * mean);
        if (gradient)
          for (const Sample& q : d) {
            const double c = s.lambda_fine * 2 * (q.v - mean) / nd;
            gz[q.k] += c / X(q.k, 2);
            gu(q.k, 0) -= c * q.dDx / q.D;
            gu(q.k, 1) -= c * q.dDy / q.D;
          }
      }
    }
    if (obs.image && obs.colours && !vis.empty()) {
      const double nv = static_cast<double>(vis.size());
      for (Eigen::Index k : vis) {
        for (int ch = 0; ch < 3; ++ch) {
          // Image channel order BGR; colours RGB.
          const int bgr = 2 - ch;
          double dIx = 0, dIy = 0;
          const double I = bilinear(*obs.image, u(k, 0), u(k, 1), bgr, &dIx, &dIy);
          const double e = I - (*obs.colours)(k, ch);
          L += s.lambda_fine * e * e / nv;
          if (gradient) {
            gu(k, 0) += s.lambda_fine * 2 * e * dIx / nv;
            gu(k, 1) += s.lambda_fine * 2 * e * dIy / nv;
          }
        }
      }
    }
  }
  if (gradient) {
    gradient->setZero();
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!front[static_cast<std::size_t>(k)]) continue;
      const Eigen::Vector3d x = X.row(k).transpose();
      const double z = x.z(), f = pose.focal_px;
      Eigen::Matrix<double, 2, 3> du_dX;
      du_dX << f / z, 0, -f * x.x() / (z * z), 0, f / z, -f * x.y() / (z * z);
      Eigen::Matrix<double, 1, 3> dL_dX = gu.row(k) * du_dX;
      dL_dX(2) += gz[k];
      const Eigen::Vector3d rc = x - pose.t;
      gradient->segment<3>(0) += (dL_dX * (-skew(rc))).transpose();
      gradient->segment<3>(3) += dL_dX.transpose();
      (*gradient)(6) += gu(k, 0) * (u(k, 0) - pose.cx) + gu(k, 1) * (u(k, 1) - pose.cy);
    }
  }
  return L;
}

double measured_splat_edge_bias(const ObjectMesh& mesh, const PointsXd& points,
                                const ObjectPose& pose, int width, int height,
                                const SplatSettings& splat) {
  PinholeCamera cam;
  cam.fx = cam.fy = pose.focal_px, cam.cx = pose.cx, cam.cy = pose.cy;
  cam.width = width, cam.height = height;
  const PointsXf V =
      ((mesh.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose())
          .cast<float>();
  RenderSettings rs;
  rs.shade = false;
  rs.near_m = 1e-6;
  const cv::Mat hard = render(cam, {RenderMesh{&V, &mesh.faces}}, rs).mask;
  const PointsXd X = (points * pose.R.transpose()).rowwise() + pose.t.transpose();
  const cv::Mat S = soft_silhouette(project(X, pose), cv::Rect(0, 0, width, height), splat);
  const double soft_area = cv::countNonZero(S >= 0.5), hard_area = cv::countNonZero(hard);
  // The outline's length: its pixel contour simplified to a polygon within 1 px (a staircase's
  // own length runs 8 % long on an edge 17 degrees off the pixel grid).
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(hard.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  double perimeter = 0;
  for (const auto& c : contours) {
    std::vector<cv::Point> poly;
    cv::approxPolyDP(c, poly, 1.0, true);
    perimeter += cv::arcLength(poly, true);
  }
  if (perimeter <= 0) return 0;
  return std::clamp((soft_area - hard_area) / perimeter, 0.0, 3 * splat.sigma_px);
}

CameraAlignmentResult align_camera(const PointsXd& points, const AlignmentObservations& obs,
                                   const ObjectPose& init, const CameraAlignmentSettings& s) {
  if (!obs.mask || cv::countNonZero(*obs.mask) == 0)
    throw std::invalid_argument("camera alignment: empty M_inpaint");
  if (points.rows() == 0) throw std::invalid_argument("camera alignment: no object points");
  const double area = cv::countNonZero(*obs.mask);
  // About half the points face the camera, `spacing` apart on the image.
  const double spacing = std::sqrt(area / (0.5 * static_cast<double>(points.rows())));
  const double sigma = std::clamp(0.8 * spacing, 0.6, 4.0);
  // How far the splats' silhouette reaches beyond the object's outline: measured on the mesh
  // at the start pose when there is one, else the straight-edge estimate.
  const double bias = obs.mesh ? measured_splat_edge_bias(*obs.mesh, points, init, obs.mask->cols,
                                                          obs.mask->rows, {sigma, 0.9})
                               : splat_edge_bias({sigma, 0.9}, spacing);
  const cv::Mat target = calibrated_target(*obs.mask, bias);
  AlignmentObservations calibrated = obs;
  calibrated.target = &target;
  SinkhornPotentials potentials;
  calibrated.sinkhorn_warm = &potentials;
  CameraAlignmentResult r;
  ObjectPose pose = init;
  Eigen::Matrix<double, 7, 1> m = Eigen::Matrix<double, 7, 1>::Zero(), v = m, g;
  constexpr double b1 = 0.9, b2 = 0.999, eps = 1e-12;
  double best = 1e300;
  bool fine = false;
  for (int it = 0; it < s.iterations; ++it) {
    double iou = 0;
    const double L = camera_alignment_loss(points, calibrated, pose, s, fine, sigma, &g, &iou);
    if (!fine && iou > s.fine_iou && s.lambda_fine > 0 &&
        (obs.depth || (obs.image && obs.colours))) {
      fine = true;  // the loss changes: restart the moments and the record
      m.setZero(), v.setZero();
      best = 1e300;
      continue;
    }
    if (L < best) best = L, r.pose = pose, r.soft_iou = iou, r.loss = L;
    if (!s.optimize_focal) g(6) = 0;
    m = b1 * m + (1 - b1) * g;
    v = b2 * v + (1 - b2) * g.cwiseProduct(g);
    const double t = it + 1, decay = 1.0 - 0.8 * it / std::max(1, s.iterations - 1);
    const Eigen::Matrix<double, 7, 1> step =
        (m / (1 - std::pow(b1, t)))
            .cwiseQuotient(((v / (1 - std::pow(b2, t))).array().sqrt() + eps).matrix());
    const Eigen::Vector3d w = -decay * s.step_rad * step.segment<3>(0);
    if (w.norm() > 0)
      pose.R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * pose.R;
    pose.t -= decay * s.step_t * pose.t.norm() * step.segment<3>(3);
    pose.focal_px *= std::exp(-decay * s.step_log_f * step(6));
    r.iterations = it + 1;
  }
  r.fine = fine;
  return r;
}

}  // namespace freehoi
