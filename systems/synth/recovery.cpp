#include "systems/synth/recovery.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "components/camera.hpp"
#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "components/contact_maps.hpp"
#include "components/frame_pair.hpp"
#include "components/hand_vertices.hpp"
#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "components/quality.hpp"
#include "components/reconstruction_quality.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_transform.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/recon/instantmesh_frame.hpp"

namespace freehoi {

namespace {

Eigen::Matrix3d mat(const nlohmann::json& j) {
  Eigen::Matrix3d R;
  if (j.size() == 9)
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = j[static_cast<std::size_t>(i)].get<double>();
  else
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        R(i, k) = j[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)].get<double>();
  return R;
}
Eigen::Vector3d vec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

ManoParams hand_of(const nlohmann::json& f) {
  ManoParams h;
  for (int i = 0; i < 45; ++i)
    h.hand_pose[static_cast<std::size_t>(i)] =
        f["hand_pose"][static_cast<std::size_t>(i)].get<float>();
  for (int i = 0; i < 3; ++i)
    h.global_rot[static_cast<std::size_t>(i)] =
        f["global_rot"][static_cast<std::size_t>(i)].get<float>(),
    h.transl[static_cast<std::size_t>(i)] = f["transl"][static_cast<std::size_t>(i)].get<float>();
  for (int i = 0; i < 10; ++i)
    h.beta[static_cast<std::size_t>(i)] = f["beta"][static_cast<std::size_t>(i)].get<float>();
  return h;
}

}  // namespace

HandErrors hand_errors(const PointsXf& estimate_m, const PointsXf& truth_m,
                       const Eigen::Matrix3d& R_estimate, const Eigen::Vector3d& t_estimate,
                       const Eigen::Matrix3d& R_truth, const Eigen::Vector3d& t_truth) {
  HandErrors e;
  e.camera_mm = mpvpe_mm(estimate_m, truth_m);
  const PointsXd ve = estimate_m.cast<double>(), vt = truth_m.cast<double>();
  // Object frames: x_object = R^T (x_camera - t), for rows (x - t)^T R.
  const PointsXd oe = (ve.rowwise() - t_estimate.transpose()) * R_estimate;
  const PointsXd ot = (vt.rowwise() - t_truth.transpose()) * R_truth;
  e.object_mm = mpvpe_mm(oe.cast<float>(), ot.cast<float>());
  const PointsXd ce = ve.rowwise() - ve.colwise().mean();
  const PointsXd ct = vt.rowwise() - vt.colwise().mean();
  e.centred_mm = mpvpe_mm(ce.cast<float>(), ct.cast<float>());
  return e;
}

Recovery recovery_of(const EntityRecord& e, const std::string& dir, const HandModel& model) {
  const auto* meta = e.find<ClipMeta>();
  const auto* fp = e.find<FramePair>();
  const auto* cam = e.find<Camera>();
  const auto* mano = e.find<ManoParams>();
  const auto* mesh = e.find<ObjectMesh>();
  // The stage reports: ReconstructionQuality, or in a store written before it, Quality's
  // names and values.
  const auto* rq = e.find<ReconstructionQuality>();
  const auto* q = e.find<Quality>();
  if (!meta || !fp || !cam || !mano || !mesh || (!rq && !q))
    throw std::runtime_error("the sample has no reconstruction");
  std::ifstream in(dir + "/gt/" + meta->video_id + ".json");
  if (!in) throw std::runtime_error("no ground truth for " + meta->video_id);
  const nlohmann::json gt = nlohmann::json::parse(in);
  const auto t = static_cast<std::size_t>(fp->hoi_frame);
  const auto& canon = gt["adapters"]["canonical"];
  const double s = canon["scale"].get<double>();
  const Eigen::Vector3d centre = vec(canon["centre_rest_m"]);
  const Eigen::Matrix3d Rc = mat(gt["adapters"]["cameras"][t]["R"]);
  const Eigen::Vector3d tc = vec(gt["adapters"]["cameras"][t]["t"]);
  const Eigen::Matrix3d Ro = mat(gt["per_frame"][t]["object_R"]);
  const Eigen::Vector3d off = vec(gt["per_frame"][t]["object_offset_m"]);
  const Eigen::Matrix3d Q = canonical_from_y_up();
  const Eigen::Matrix3d R_true = Rc * Ro * Q.transpose();
  const Eigen::Vector3d t_true = Rc * (Ro * centre + off) + tc;
  const double lambda_true = 1 / s;
  Recovery r;
  const double elevation_deg = rq ? rq->elevation_deg : q->get("elevation_deg");
  const double lambda = rq ? rq->metres_per_canonical_unit : q->get("metres_per_canonical_unit");
  r.elevation_err_deg = std::abs(elevation_deg - canon["elevation_deg"].get<double>());
  const Eigen::Matrix3d R = cam->R.cast<double>();
  r.rotation_err_deg = Eigen::AngleAxisd(R.transpose() * R_true).angle() * 180 / M_PI;
  r.translation_err = (cam->t.cast<double>() - t_true).norm() / t_true.norm();
  r.scale_err = std::abs(lambda / lambda_true - 1);
  // Hands in the camera frame.
  const HandPose truth =
      pose_hand(model, transform_hand(model, hand_of(gt["per_frame"][t]), Rc, tc));
  const HandPose est = pose_hand(model, transform_hand(model, *mano, R, cam->t.cast<double>()));
  const HandErrors errors =
      hand_errors(est.vertices, truth.vertices, R, cam->t.cast<double>(), R_true, t_true);
  r.mpvpe_mm = errors.camera_mm;
  r.mpvpe_object_mm = errors.object_mm;
  r.mpvpe_centred_mm = errors.centred_mm;
  const HandObservation init =
      read_hamer_file(dir + "/hamer/" + meta->video_id + ".json", fp->hoi_frame);
  r.mpvpe_init_mm = mpvpe_mm(pose_hand(model, init.hand).vertices, truth.vertices);
  // Contact: the true object (rest mesh from the canonical file) placed by the true pose.
  MeshLoadSettings load;
  load.drop_degenerate_faces = true;
  const ObjectMesh canonical = load_mesh_file(dir + "/meshes/" + meta->video_id + ".obj", load);
  ObjectMesh true_obj = canonical;
  true_obj.vertices =
      (((canonical.vertices.cast<double>() * R_true.transpose()) * lambda_true).rowwise() +
       t_true.transpose())
          .cast<float>();
  const ContactMapResult want = compute_contact_maps(
      sample_surface_points(true_obj, 3000, 1).points_m(), truth.vertices.cast<double>());
  if (const auto* cm = e.find<ContactMaps>(); cm && cm->hand.size() == want.hand.size())
    r.contact_iou = part_scores(cm->hand, want.hand).iou;
  // The same true hand with a second sample of the surface: what the sampling alone moves.
  const ContactMapResult again = compute_contact_maps(
      sample_surface_points(true_obj, 3000, 2).points_m(), truth.vertices.cast<double>());
  r.contact_iou_truth = part_scores(again.hand, want.hand).iou;
  const ObjectMesh sealed = seal_mesh(*mesh);
  const auto* hv = e.find<HandVertices>();
  if (hv) {
    r.pd_cm = penetration_depth_cm(hv->vertices, sealed);
    ObjectMesh hand{hv->vertices, model.faces, {}};
    r.pv_cm3 = penetration_volume_cm3(seal_mesh(hand), sealed);
  }
  return r;
}

RecoveryTable recovery_table(const std::string& store_dir, const std::string& clips_dir,
                             const HandModel& model) {
  StoreReader reader(store_dir, component_catalog());
  RecoveryTable t;
  for (EntityId id : reader.ids()) {
    EntityRecord e;
    reader.read(id, e);
    if (e.find<Failure>()) {
      ++t.failed;
      continue;
    }
    t.samples.push_back(recovery_of(e, clips_dir, model));
    t.video_ids.push_back(e.find<ClipMeta>() ? e.find<ClipMeta>()->video_id : std::to_string(id));
  }
  for (const Recovery& r : t.samples) t.silent_failures += is_silent_failure(r);
  // The hand relative to the object (what a sample stores) first, the camera frame beside it.
  const std::vector<std::pair<std::string, double Recovery::*>> fields = {
      {"mpvpe_object_mm", &Recovery::mpvpe_object_mm},
      {"mpvpe_mm", &Recovery::mpvpe_mm},
      {"elevation_err_deg", &Recovery::elevation_err_deg},
      {"rotation_err_deg", &Recovery::rotation_err_deg},
      {"translation_err_pct", &Recovery::translation_err},
      {"scale_err", &Recovery::scale_err},
      {"mpvpe_init_mm", &Recovery::mpvpe_init_mm},
      {"mpvpe_centred_mm", &Recovery::mpvpe_centred_mm},
      {"contact_iou", &Recovery::contact_iou},
      {"contact_iou_truth", &Recovery::contact_iou_truth},
      {"pd_cm", &Recovery::pd_cm},
      {"pv_cm3", &Recovery::pv_cm3}};
  for (const auto& [name, field] : fields) {
    std::vector<double> v;
    for (const Recovery& r : t.samples)
      v.push_back(r.*field * (name == "translation_err_pct" ? 100.0 : 1.0));
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    const std::size_t n = v.size();
    const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    t.summary.push_back({name, {mean, median}});
  }
  return t;
}

bool is_silent_failure(const Recovery& r) {
  return r.rotation_err_deg > kSilentRotationDeg || r.mpvpe_object_mm > kSilentObjectMpvpeMm;
}

double RecoveryTable::silent_failure_share() const {
  return samples.empty()
             ? 0.0
             : static_cast<double>(silent_failures) / static_cast<double>(samples.size());
}

std::string RecoveryTable::markdown() const {
  std::string s = "| figure (" + std::to_string(samples.size()) + " reconstructed, " +
                  std::to_string(failed) + " failed) | mean | median |\n|---|---:|---:|\n";
  char line[200];
  std::snprintf(line, sizeof line,
                "| silent failures (accepted, rotation > %.0f deg or object-frame MPVPE > %.0f "
                "mm) | %zu | %.1f %% |\n",
                kSilentRotationDeg, kSilentObjectMpvpeMm, silent_failures,
                100 * silent_failure_share());
  s += line;
  for (const auto& [name, mm] : summary) {
    std::snprintf(line, sizeof line, "| %s | %.3f | %.3f |\n", name.c_str(), mm.first, mm.second);
    s += line;
  }
  return s;
}

nlohmann::json RecoveryTable::json() const {
  nlohmann::json j{{"reconstructed", samples.size()},
                   {"failed", failed},
                   {"silent_failures", silent_failures},
                   {"silent_failure_share", silent_failure_share()}};
  for (const auto& [name, mm] : summary)
    j["summary"][name] = {{"mean", mm.first}, {"median", mm.second}};
  j["samples"] = nlohmann::json::array();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Recovery& r = samples[i];
    j["samples"].push_back({{"video_id", video_ids[i]},
                            {"elevation_err_deg", r.elevation_err_deg},
                            {"rotation_err_deg", r.rotation_err_deg},
                            {"translation_err_pct", 100 * r.translation_err},
                            {"scale_err", r.scale_err},
                            {"mpvpe_mm", r.mpvpe_mm},
                            {"mpvpe_init_mm", r.mpvpe_init_mm},
                            {"mpvpe_object_mm", r.mpvpe_object_mm},
                            {"mpvpe_centred_mm", r.mpvpe_centred_mm},
                            {"contact_iou", r.contact_iou},
                            {"contact_iou_truth", r.contact_iou_truth},
                            {"pd_cm", r.pd_cm},
                            {"pv_cm3", r.pv_cm3},
                            {"silent_failure", is_silent_failure(r)}});
  }
  return j;
}

}  // namespace freehoi
