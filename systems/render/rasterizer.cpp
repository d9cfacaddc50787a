#include "systems/render/rasterizer.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "systems/mesh/vertex_normals.hpp"

namespace freehoi {

namespace {

struct ScreenTriangle {
  int mesh;
  int corner[3];            // vertex indices
  double u[3], v[3], z[3];  // pixel coordinates and camera depth
  int u0, u1, v0, v1;       // pixel bounding box, inclusive
};

}  // namespace

RenderImages render(const PinholeCamera& cam, const std::vector<RenderMesh>& meshes,
                    const RenderSettings& settings) {
  if (cam.width <= 0 || cam.height <= 0)
    throw std::invalid_argument("render: camera has no image size");
  const int W = cam.width, H = cam.height;
  // Camera-space vertices and smooth normals per mesh.
  std::vector<PointsXd> camv(meshes.size()), camn(meshes.size());
  std::vector<ScreenTriangle> tris;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const RenderMesh& mesh = meshes[m];
    if (!mesh.vertices || !mesh.faces)
      throw std::invalid_argument("render: mesh " + std::to_string(m) + " lacks vertices or faces");
    const PointsXf& V = *mesh.vertices;
    const FacesXi& F = *mesh.faces;
    if (F.size() && F.maxCoeff() >= V.rows())
      throw std::invalid_argument("render: mesh " + std::to_string(m) +
                                  " has a face index out of range");
    camv[m] = (V.cast<double>() * cam.R.transpose()).rowwise() + cam.t.transpose();
    camn[m] = area_weighted_vertex_normals(camv[m], F);
    camn[m].rowwise().normalize();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      ScreenTriangle t;
      t.mesh = static_cast<int>(m);
      bool visible = true;
      double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
      for (int k = 0; k < 3; ++k) {
        t.corner[k] = F(f, k);
        const Eigen::Vector3d p = camv[m].row(F(f, k));
        if (p.z() < settings.near_m) visible = false;
        t.z[k] = p.z();
        t.u[k] = cam.fx * p.x() / p.z() + cam.cx;
        t.v[k] = cam.fy * p.y() / p.z() + cam.cy;
        umin = std::min(umin, t.u[k]), umax = std::max(umax, t.u[k]);
        vmin = std::min(vmin, t.v[k]), vmax = std::max(vmax, t.v[k]);
      }
      if (!visible) continue;
      t.u0 = std::max(0, static_cast<int>(std::ceil(umin)));
      t.u1 = std::min(W - 1, static_cast<int>(std::floor(umax)));
      t.v0 = std::max(0, static_cast<int>(std::ceil(vmin)));
      t.v1 = std::min(H - 1, static_cast<int>(std::floor(vmax)));
      if (t.u0 > t.u1 || t.v0 > t.v1) continue;
      tris.push_back(t);
    }
  }
  // Bin triangles into bands of rows; each band is drawn by one task, so no locking.
  const int band = std::max(1, settings.band_rows);
  const int bands = (H + band - 1) / band;
  std::vector<std::vector<int>> binned(static_cast<std::size_t>(bands));
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int b = tris[i].v0 / band; b <= tris[i].v1 / band; ++b)
      binned[static_cast<std::size_t>(b)].push_back(static_cast<int>(i));

  RenderImages out;
  const cv::Vec3b bg(static_cast<uchar>(std::lround(255 * settings.background[2])),
                     static_cast<uchar>(std::lround(255 * settings.background[1])),
                     static_cast<uchar>(std::lround(255 * settings.background[0])));
  out.color = cv::Mat(H, W, CV_8UC3, bg);
  out.depth = cv::Mat::zeros(H, W, CV_32F);
  out.mask = cv::Mat::zeros(H, W, CV_8U);
  out.mesh_index = cv::Mat(H, W, CV_16S, cv::Scalar(-1));
  out.label = cv::Mat(H, W, CV_32S, cv::Scalar(-1));
  tbb::parallel_for(0, bands, [&](int b) {
    const int r0 = b * band, r1 = std::min(H, r0 + band) - 1;
    for (int ti : binned[static_cast<std::size_t>(b)]) {
      const ScreenTriangle& t = tris[static_cast<std::size_t>(ti)];
      const double area =
          (t.u[1] - t.u[0]) * (t.v[2] - t.v[0]) - (t.u[2] - t.u[0]) * (t.v[1] - t.v[0]);
      if (std::abs(area) < 1e-12) continue;
      const RenderMesh& mesh = meshes[static_cast<std::size_t>(t.mesh)];
      for (int y = std::max(r0, t.v0); y <= std::min(r1, t.v1); ++y) {
        float* depth = out.depth.ptr<float>(y);
        for (int x = t.u0; x <= t.u1; ++x) {
          // Screen-space barycentrics (edge functions); both windings are drawn.
          double w[3];
          for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            w[k] = ((t.u[j] - t.u[i]) * (y - t.v[i]) - (t.v[j] - t.v[i]) * (x - t.u[i])) / area;
          }
          if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
          const double inv_z = w[0] / t.z[0] + w[1] / t.z[1] + w[2] / t.z[2];
          const double z = 1.0 / inv_z;
          if (depth[x] != 0 && depth[x] <= z) continue;
          depth[x] = static_cast<float>(z);
          double pc[3];  // perspective-correct barycentrics
          for (int k = 0; k < 3; ++k) pc[k] = w[k] / t.z[k] * z;
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          Eigen::Vector3f base = mesh.color;
          if (mesh.vertex_colors) base.setZero();
          for (int k = 0; k < 3; ++k) {
            n += pc[k] * camn[static_cast<std::size_t>(t.mesh)].row(t.corner[k]).transpose();
            if (mesh.vertex_colors)
              base += static_cast<float>(pc[k]) * mesh.vertex_colors->row(t.corner[k]).transpose();
          }
          float shade = 1.0f;
          if (settings.shade) {
            const Eigen::Vector3d ray =
                Eigen::Vector3d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.0).normalized();
            shade = static_cast<float>(0.3 + 0.7 * std::abs(n.normalized().dot(ray)));
          }
          const Eigen::Vector3f c = (base * shade).cwiseMax(0.0f).cwiseMin(1.0f) * 255.0f;
          out.color.at<cv::Vec3b>(y, x) = cv::Vec3b(
              static_cast<uchar>(c[2]), static_cast<uchar>(c[1]), static_cast<uchar>(c[0]));
          out.mask.at<uchar>(y, x) = 255;
          out.mesh_index.at<short>(y, x) = static_cast<short>(t.mesh);
          if (mesh.vertex_labels) {
            const int k = static_cast<int>(std::max_element(pc, pc + 3) - pc);
            out.label.at<int>(y, x) = (*mesh.vertex_labels)[static_cast<std::size_t>(t.corner[k])];
          } else {
            out.label.at<int>(y, x) = -1;
          }
        }
      }
    }
  });
  return out;
}

}  // namespace freehoi
