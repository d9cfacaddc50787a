#include "systems/render/previews.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "components/contact_maps.hpp"
#include "components/hand_vertices.hpp"
#include "engine/system.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/render/contact_heat.hpp"

namespace freehoi {

Eigen::Vector3f hand_part_color(int part) {
  // Pads warm, nails pale, knuckles dark, per finger a hue; palm green, back blue.
  static const std::array<Eigen::Vector3f, 5> finger = {
      Eigen::Vector3f(0.90f, 0.20f, 0.20f), Eigen::Vector3f(0.95f, 0.60f, 0.10f),
      Eigen::Vector3f(0.85f, 0.85f, 0.15f), Eigen::Vector3f(0.60f, 0.25f, 0.80f),
      Eigen::Vector3f(0.95f, 0.40f, 0.70f)};
  if (part < 5) return finger[static_cast<std::size_t>(part)];
  if (part < 10)
    return 0.45f * finger[static_cast<std::size_t>(part - 5)] + Eigen::Vector3f::Constant(0.55f);
  if (part < 15) return 0.55f * finger[static_cast<std::size_t>(part - 10)];
  return part == 15 ? Eigen::Vector3f(0.30f, 0.75f, 0.35f) : Eigen::Vector3f(0.30f, 0.45f, 0.85f);
}

namespace {

cv::Scalar bgr(const Eigen::Vector3f& c) { return cv::Scalar(255 * c[2], 255 * c[1], 255 * c[0]); }

}  // namespace

cv::Mat render_hand_parts(const HandModel& model, int view_size) {
  const std::vector<int> labels = label_hand_parts(model);
  const PointsXf vertices = model.v_template.cast<float>();
  ColorsXf colors(vertices.rows(), 3);
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    colors.row(v) = hand_part_color(labels[static_cast<std::size_t>(v)]).transpose();
  RenderMesh mesh;
  mesh.vertices = &vertices;
  mesh.faces = &model.faces;
  mesh.vertex_colors = &colors;
  const Eigen::Vector3d palmar = palmar_direction(model);
  const Eigen::Vector3d up = bone_axis(model, 0);
  const PinholeCamera palm_view =
      PinholeCamera::framing(vertices, -palmar, up, view_size, view_size);
  const PinholeCamera back_view =
      PinholeCamera::framing(vertices, palmar, up, view_size, view_size);
  const cv::Mat a = render(palm_view, {mesh}).color, b = render(back_view, {mesh}).color;
  const int legend_w = 190;
  cv::Mat out(view_size, 2 * view_size + legend_w, CV_8UC3, cv::Scalar(255, 255, 255));
  a.copyTo(out(cv::Rect(0, 0, view_size, view_size)));
  b.copyTo(out(cv::Rect(view_size, 0, view_size, view_size)));
  cv::putText(out, "palmar", {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 0, 0}, 2);
  cv::putText(out, "dorsal", {view_size + 10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 0, 0}, 2);
  for (int p = 0; p < kHandParts; ++p) {
    const int y = 16 + p * 22;
    cv::rectangle(out, cv::Rect(2 * view_size + 8, y - 12, 16, 16), bgr(hand_part_color(p)),
                  cv::FILLED);
    cv::putText(out, kHandPartNames[static_cast<std::size_t>(p)], {2 * view_size + 30, y + 2},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  }
  cv::putText(out, model.name, {10, view_size - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {60, 60, 60},
              1);
  return out;
}

cv::Mat render_sample(const SampleView& s, int view_size) {
  std::vector<RenderMesh> meshes;
  ColorsXf object_colors, hand_colors;
  PointsXf all(0, 3);
  const Eigen::Vector3f red(0.9f, 0.1f, 0.1f);
  if (s.object) {
    RenderMesh m;
    m.vertices = &s.object->vertices;
    m.faces = &s.object->faces;
    m.color = {0.75f, 0.75f, 0.72f};
    const auto nv = static_cast<std::size_t>(s.object->vertices.rows());
    const bool contact = s.object_contact && s.object_contact->size() == nv;
    const bool heat = s.object_heat && s.object_heat->size() == nv;
    if (contact || heat) {
      object_colors.resize(s.object->vertices.rows(), 3);
      for (std::size_t v = 0; v < nv; ++v) {
        Eigen::Vector3f c = m.color;
        if (heat) c += (*s.object_heat)[v] * (red - c);
        if (contact && (*s.object_contact)[v]) c = red;
        object_colors.row(static_cast<Eigen::Index>(v)) = c.transpose();
      }
      m.vertex_colors = &object_colors;
    }
    meshes.push_back(m);
    all = s.object->vertices;
  }
  if (s.hand_vertices && s.hand_faces) {
    RenderMesh m;
    m.vertices = s.hand_vertices;
    m.faces = s.hand_faces;
    m.color = {0.85f, 0.70f, 0.60f};
    const Eigen::Index nv = s.hand_vertices->rows();
    const bool heat = s.hand_heat && s.hand_heat->size() == static_cast<std::size_t>(nv);
    if (s.hand_labels || s.hand_contact || heat) {
      hand_colors.resize(nv, 3);
      for (Eigen::Index v = 0; v < nv; ++v) {
        Eigen::Vector3f c = m.color;
        if (s.hand_labels) c = hand_part_color((*s.hand_labels)[static_cast<std::size_t>(v)]);
        if (heat) c += (*s.hand_heat)[static_cast<std::size_t>(v)] * (red - c);
        if (s.hand_contact && (*s.hand_contact)[static_cast<std::size_t>(v)]) c = red;
        hand_colors.row(v) = c.transpose();
      }
      m.vertex_colors = &hand_colors;
    }
    meshes.push_back(m);
    PointsXf joined(all.rows() + nv, 3);
    joined << all, *s.hand_vertices;
    all = joined;
  }
  if (meshes.empty()) throw std::invalid_argument("render_sample: nothing to draw");
  const std::array<Eigen::Vector3d, 3> dirs = {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(-1, 0, 0),
                                               Eigen::Vector3d(0, -1, -0.01)};
  const std::array<Eigen::Vector3d, 3> ups = {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 1, 0),
                                              Eigen::Vector3d(0, 0, -1)};
  cv::Mat out(view_size, 3 * view_size, CV_8UC3);
  for (int i = 0; i < 3; ++i) {
    const PinholeCamera cam =
        PinholeCamera::framing(all, dirs[static_cast<std::size_t>(i)],
                               ups[static_cast<std::size_t>(i)], view_size, view_size);
    render(cam, meshes).color.copyTo(out(cv::Rect(i * view_size, 0, view_size, view_size)));
  }
  return out;
}

void write_png(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write " + path);
}

cv::Mat render_entity(const ComponentAccess& e, int size) {
  SampleView view;
  view.object = e.find<ObjectMesh>();
  const auto* hand = e.find<HandVertices>();
  std::shared_ptr<const LabelledHand> model;
  if (hand && hand->vertices.rows()) {
    try {
      model = labelled_hand(hand->model);
    } catch (const std::exception& ex) {
      throw ComponentError("HandVertices", "hand model '" + hand->model + "': " + ex.what());
    }
    if (model->model.num_vertices() != hand->vertices.rows())
      throw ComponentError("HandVertices", "has " + std::to_string(hand->vertices.rows()) +
                                               " vertices, model " + hand->model + " " +
                                               std::to_string(model->model.num_vertices()));
    view.hand_vertices = &hand->vertices;
    view.hand_faces = &model->model.faces;
    if (const auto* c = e.find<ContactMaps>();
        c && c->hand.size() == static_cast<std::size_t>(hand->vertices.rows()))
      view.hand_contact = &c->hand;
  }
  if (!view.object && !view.hand_vertices)
    throw ComponentError("ObjectMesh",
                         "the entity has neither ObjectMesh nor HandVertices to render");
  std::vector<float> object_heat, hand_heat;
  if (view.object && view.hand_vertices && view.object->faces.rows() > 0) {
    const MeshDistance hand_surface(hand->vertices.cast<double>(), model->model.faces);
    const MeshDistance object_surface(view.object->vertices.cast<double>(), view.object->faces);
    object_heat = contact_heat(view.object->vertices, hand_surface);
    hand_heat = contact_heat(hand->vertices, object_surface);
    view.object_heat = &object_heat;
    view.hand_heat = &hand_heat;
  }
  return render_sample(view, size);
}

}  // namespace freehoi
