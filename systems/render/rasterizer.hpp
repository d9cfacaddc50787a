// A small CPU rasterizer: triangle meshes through a pinhole camera into colour (vertex or
// uniform colours with Lambert shading from the camera), depth, silhouette mask, mesh index
// and per-vertex-label images. Parallel over bands of image rows (oneTBB); a z-buffer
// resolves visibility; depth and attributes are interpolated perspective-correctly.
// Triangles with a vertex closer than near_m are dropped (no clipping): keep the camera clear
// of the geometry.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "systems/render/camera.hpp"

namespace freehoi {

using ColorsXf = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct RenderMesh {
  const PointsXf* vertices = nullptr;               // (V, 3) world, metres; not owned
  const FacesXi* faces = nullptr;                   // (F, 3); not owned
  Eigen::Vector3f color{0.7f, 0.7f, 0.7f};          // RGB 0-1, used when vertex_colors is null
  const ColorsXf* vertex_colors = nullptr;          // (V, 3) RGB 0-1, optional; not owned
  const std::vector<int>* vertex_labels = nullptr;  // (V,), optional; not owned
};

struct RenderSettings {
  Eigen::Vector3f background{1.0f, 1.0f, 1.0f};  // RGB 0-1
  bool shade = true;                             // Lambert shading with the light at the camera
  double near_m = 1e-3;  // triangles with a vertex nearer than this are dropped
  int band_rows = 16;    // rows per parallel task
};

struct RenderImages {
  cv::Mat color;       // CV_8UC3, BGR (OpenCV's order, ready for cv::imwrite)
  cv::Mat depth;       // CV_32F, camera z in metres, 0 where nothing was drawn
  cv::Mat mask;        // CV_8U, 255 where a mesh was drawn
  cv::Mat mesh_index;  // CV_16S, index into the meshes, -1 for background
  cv::Mat label;       // CV_32S, label of the nearest corner's vertex, -1 where none
};

// Throws std::invalid_argument for a camera without a size or a mesh without vertices/faces.
RenderImages render(const PinholeCamera& camera, const std::vector<RenderMesh>& meshes,
                    const RenderSettings& settings = {});

}  // namespace freehoi
