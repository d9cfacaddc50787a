// PNG previews built on the rasterizer: the labelled hand (palmar and dorsal views), and a
// sample (object and hand, contacts highlighted) from several views.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "components/object_mesh.hpp"
#include "engine/component_access.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {

// RGB 0-1 colour of hand part p (0-16), distinct per part.
Eigen::Vector3f hand_part_color(int part);

// Palmar and dorsal views of the rest-pose hand coloured by part, with a legend. BGR image.
cv::Mat render_hand_parts(const HandModel& model, int view_size = 480);

struct SampleView {
  const ObjectMesh* object = nullptr;                         // optional
  const std::vector<std::uint8_t>* object_contact = nullptr;  // per object *vertex*, optional
  const PointsXf* hand_vertices = nullptr;                    // optional
  const FacesXi* hand_faces = nullptr;
  const std::vector<std::uint8_t>* hand_contact = nullptr;  // per hand vertex, optional
  const std::vector<int>* hand_labels = nullptr;            // colour the hand by part instead
  // Contact heat per vertex in [0, 1] (contact_heat.hpp), optional: shades towards red.
  const std::vector<float>* object_heat = nullptr;
  const std::vector<float>* hand_heat = nullptr;
};

// Three views (front, side, top) of a sample side by side; contacts in red, contact heat as a
// ramp from the mesh's colour to red. BGR image.
cv::Mat render_sample(const SampleView& sample, int view_size = 400);

// The three views of one entity: its ObjectMesh and its HandVertices (posed with the faces of
// the hand model they name), hand contacts from ContactMaps, and, when it has both meshes, the
// contact heat of each against the other (range 10 mm). Throws ComponentError when the
// entity has neither, or its vertices do not fit their model.
cv::Mat render_entity(const ComponentAccess& entity, int view_size = 400);

// cv::imwrite with a clear error naming the file.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace freehoi
