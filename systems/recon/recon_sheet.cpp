#include "systems/recon/recon_sheet.hpp"

#include <opencv2/imgproc.hpp>

#include "components/camera.hpp"
#include "components/hand_vertices.hpp"
#include "components/object_mesh.hpp"
#include "engine/failure.hpp"
#include "engine/utf8.hpp"
#include "systems/recon/recon_state.hpp"
#include "systems/render/previews.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

const cv::Scalar kGreen(0, 200, 0), kYellow(0, 220, 255), kWhite(255, 255, 255);

void label(cv::Mat& panel, const std::string& text, int line = 0) {
  const cv::Point at(4, 14 + 14 * line);
  cv::putText(panel, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(panel, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, kWhite, 1, cv::LINE_AA);
}

void outline(cv::Mat& panel, const cv::Mat& mask, const cv::Scalar& colour) {
  if (mask.empty()) return;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(panel, contours, -1, colour, 1, cv::LINE_AA);
}

// `meshes` rendered with `camera` and laid over `image` at half opacity.
cv::Mat overlay(const cv::Mat& image, const PinholeCamera& camera,
                const std::vector<RenderMesh>& meshes) {
  const RenderImages r = render(camera, meshes);
  cv::Mat out = image.clone();
  cv::Mat blend;
  cv::addWeighted(image, 0.4, r.color, 0.6, 0, blend);
  blend.copyTo(out, r.mask);
  return out;
}

PinholeCamera image_camera(const cv::Mat& image, double focal_px, double cx, double cy) {
  PinholeCamera c;
  c.fx = c.fy = focal_px;
  c.cx = cx;
  c.cy = cy;
  c.width = image.cols;
  c.height = image.rows;
  return c;
}

}  // namespace

cv::Mat reconstruction_sheet(const ComponentAccess& e, const HandModel& model) {
  const PairImages* pair = e.find<PairImages>();
  const int w = pair ? pair->hoi.cols : 320, h = pair ? pair->hoi.rows : 240;
  const cv::Mat grey(h, w, CV_8UC3, cv::Scalar(90, 90, 90));
  std::vector<cv::Mat> panels(6, cv::Mat());
  for (auto& p : panels) p = grey.clone();
  if (pair) {
    panels[0] = pair->ref.clone();
    outline(panels[0], pair->ref_mask, kGreen);
    label(panels[0], "I_ref, M_ref");
    panels[1] = pair->hoi.clone();
    outline(panels[1], pair->inpaint_mask, kYellow);
    label(panels[1], "I_hoi, M_inpaint");
  }
  const HandInCamera* hic = e.find<HandInCamera>();
  if (pair && hic) {
    const HandPose posed = pose_hand(model, hic->observation.hand);
    RenderMesh hm;
    hm.vertices = &posed.vertices;
    hm.faces = &model.faces;
    hm.color = {0.9f, 0.6f, 0.5f};
    panels[2] = overlay(pair->hoi, hic->camera, {hm});
    label(panels[2], "1: initial hand");
    if (const ObjectElevation* el = e.find<ObjectElevation>())
      label(panels[2],
            "elevation " + cv::format("%.1f deg, IoU %.2f", el->result.elevation_deg,
                                      el->result.silhouette_iou),
            1);
  }
  const CanonicalObject* obj = e.find<CanonicalObject>();
  const ObjectInCamera* placed = e.find<ObjectInCamera>();
  if (pair && obj && placed) {
    const ObjectPose& p = placed->pose();
    const PointsXf v =
        ((obj->mesh.vertices.cast<double>() * p.R.transpose()).rowwise() + p.t.transpose())
            .cast<float>();
    RenderMesh om;
    om.vertices = &v;
    om.faces = &obj->mesh.faces;
    om.color = {0.4f, 0.6f, 0.9f};
    panels[3] = overlay(pair->hoi, image_camera(pair->hoi, p.focal_px, p.cx, p.cy), {om});
    outline(panels[3], pair->inpaint_mask, kYellow);
    label(panels[3], cv::format("2: camera, soft IoU %.2f", placed->soft_iou()));
  }
  const Camera* cam = e.find<Camera>();
  const ObjectMesh* mesh = e.find<ObjectMesh>();
  const HandVertices* hand = e.find<HandVertices>();
  if (pair && cam && mesh && hand && hand->vertices.rows() == model.v_template.rows()) {
    PinholeCamera c = image_camera(pair->hoi, cam->K(0, 0), cam->K(0, 2), cam->K(1, 2));
    c.fy = cam->K(1, 1);
    c.R = cam->R.cast<double>();
    c.t = cam->t.cast<double>();
    RenderMesh om, hm;
    om.vertices = &mesh->vertices;
    om.faces = &mesh->faces;
    om.color = {0.4f, 0.6f, 0.9f};
    hm.vertices = &hand->vertices;
    hm.faces = &model.faces;
    hm.color = {0.9f, 0.6f, 0.5f};
    panels[4] = overlay(pair->hoi, c, {om, hm});
    label(panels[4], "3: refined hand and object");
  }
  if (const Failure* f = e.find<Failure>()) {
    label(panels[5], "failed in " + f->system);
    if (!f->category.empty()) label(panels[5], f->category, 1);
    const std::string& m = f->message;
    for (std::size_t at = 0, line = 2; at < m.size() && line < 14; ++line) {
      // Lines of up to 48 bytes, cut between characters (a name in the message may be UTF-8).
      const std::string piece = utf8_prefix(std::string_view(m).substr(at), 48);
      label(panels[5], piece.empty() ? m.substr(at, 1) : piece, static_cast<int>(line));
      at += piece.empty() ? 1 : piece.size();
    }
  } else {
    label(panels[5], "reconstructed");
  }
  for (auto& p : panels)
    if (p.size() != cv::Size(w, h)) cv::resize(p, p, cv::Size(w, h));
  cv::Mat row1, row2, sheet;
  cv::hconcat(std::vector<cv::Mat>{panels[0], panels[1], panels[2]}, row1);
  cv::hconcat(std::vector<cv::Mat>{panels[3], panels[4], panels[5]}, row2);
  cv::vconcat(row1, row2, sheet);
  if (mesh && hand) {
    cv::Mat views = render_entity(e, w);
    cv::resize(views, views, cv::Size(3 * w, views.rows * 3 * w / views.cols));
    cv::vconcat(sheet, views, sheet);
  }
  return sheet;
}

}  // namespace freehoi
