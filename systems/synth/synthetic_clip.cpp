#include "systems/synth/synthetic_clip.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "engine/settings.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/hand/hand_transform.hpp"
#include "systems/hand/scripted_placement.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/mesh/solid_grid.hpp"
#include "systems/render/rasterizer.hpp"
#include "systems/synth/adapter_files.hpp"
#include "systems/synth/input_profile.hpp"
#include "systems/video/annotations.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

const char* template_for(const std::string& action) {
  if (action == "push") return "Pushing [something] from right to left";
  if (action == "poke")
    return "Poking [something] so lightly that it doesn't or almost doesn't move";
  if (action == "lift") return "Lifting [something] up completely, then letting it drop down";
  if (action == "spin") return "Pushing [something] so it spins";
  throw std::invalid_argument("synthetic clip: unknown action '" + action +
                              "' (poke, push, lift, spin)");
}

// A patchwork texture: each 8 mm cell of the object gets a colour from a hash of the cell.
ColorsXf patchwork(const PointsXf& v) {
  ColorsXf c(v.rows(), 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    std::uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) {
      h ^= static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v(i, k) / 0.008f)) +
                                      1000);
      h *= 1099511628211ull;
    }
    for (int k = 0; k < 3; ++k)
      c(i, k) = 0.15f + 0.8f * static_cast<float>((h >> (8 * k)) & 255) / 255.0f;
  }
  return c;
}

// The table: a square of side 2 * half_m on y = 0 around the object, in 2 cm tiles of
// slightly different browns (each tile its own four vertices, so colours do not blend).
struct Table {
  PointsXf vertices;
  FacesXi faces;
  ColorsXf colors;
};
Table make_table(double half_m) {
  constexpr double tile = 0.02;
  const int n = static_cast<int>(std::ceil(2 * half_m / tile));
  Table t;
  t.vertices.resize(4 * n * n, 3);
  t.colors.resize(4 * n * n, 3);
  t.faces.resize(2 * n * n, 3);
  for (int i = 0, q = 0; i < n; ++i)
    for (int j = 0; j < n; ++j, ++q) {
      const float x0 = static_cast<float>(-half_m + i * tile),
                  z0 = static_cast<float>(-half_m + j * tile), d = static_cast<float>(tile);
      const std::uint64_t h =
          (static_cast<std::uint64_t>(i) * 73856093u) ^ (static_cast<std::uint64_t>(j) * 19349663u);
      const float shade = 0.85f + 0.3f * static_cast<float>(h % 97) / 97.0f;
      const float corners[4][2] = {{x0, z0}, {x0 + d, z0}, {x0 + d, z0 + d}, {x0, z0 + d}};
      for (int c = 0; c < 4; ++c) {
        t.vertices.row(4 * q + c) << corners[c][0], 0.0f, corners[c][1];
        t.colors.row(4 * q + c) << 0.55f * shade, 0.40f * shade, 0.27f * shade;
      }
      t.faces.row(2 * q) << 4 * q, 4 * q + 2, 4 * q + 1;
      t.faces.row(2 * q + 1) << 4 * q, 4 * q + 3, 4 * q + 2;
    }
  return t;
}

Box2D box_of(const cv::Mat& mask, const std::string& category, bool* present) {
  const cv::Rect r = cv::boundingRect(mask);
  *present = r.area() > 0;
  Box2D b;
  b.x1 = static_cast<float>(r.x), b.y1 = static_cast<float>(r.y);
  b.x2 = static_cast<float>(r.x + r.width), b.y2 = static_cast<float>(r.y + r.height);
  b.category = category;
  return b;
}

double lowest_point_m(const HandModel& model, const ManoParams& h) {
  return static_cast<double>(pose_hand(model, h).vertices.col(1).minCoeff());
}

}  // namespace

ManoParams grip_above_table(const HandModel& model, const ObjectMesh& object,
                            const std::string& action) {
  constexpr double kClearance = -0.5e-3;  // metres: skin may press on the table top a little
  // Every candidate walks out of, and is measured against, the same sealed surface.
  const ObjectMesh sealed = seal_mesh(object);
  const MeshDistance surface(sealed.vertices.cast<double>(), sealed.faces);
  PlacementVariation v;
  if (action == "push") v.curl = 0;  // the script's push is a flat hand
  ManoParams best = scripted_placement(model, object, action, v, surface, 2e-3);
  double best_y = lowest_point_m(model, best);
  if (best_y >= kClearance) return best;
  // A variation may not reach deeper than 2 mm into the object: the
  // deepest hand vertex inside (InsideTest's parity vote) from the surface.
  const InsideTest inside(sealed.vertices, sealed.faces);
  auto depth = [&](const HandPose& pose) {
    double deepest = 0;
    for (Eigen::Index i = 0; i < pose.vertices.rows(); ++i) {
      const Eigen::Vector3d p = pose.vertices.row(i).cast<double>().transpose();
      if (inside.inside(p)) deepest = std::max(deepest, surface.closest(p).distance);
    }
    return deepest;
  };
  const double allowed = 2e-3;  // scripted_placement walks its grip out to this
  // A push or lift is the palm's: a variation whose palm ends more than 3 mm from the surface
  // (the walk out of a tilted hand's fingers can leave only their tips on the object) is none.
  const std::vector<int> parts = label_hand_parts(model);
  // A poke's: any vertex.
  auto touches = [&](const HandPose& pose) {
    for (Eigen::Index i = 0; i < pose.vertices.rows(); ++i)
      if ((action == "poke" || parts[static_cast<std::size_t>(i)] == 15) &&  // 15: the palm
          surface.closest(pose.vertices.row(i).cast<double>().transpose()).distance < 3e-3)
        return true;
    return false;
  };
  // The script's approach tilted up (a push) or towards the camera (from above), and the
  // hand rolled about it: the nearest variation of the script that clears the table.
  const Eigen::Vector3d axis =
      action == "push" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d tilt_to =
      action == "push" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  for (double tilt_deg : {0.0, 20.0, 35.0, 50.0})
    for (double roll_deg :
         {0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0, 120.0, -120.0, 150.0, -150.0, 180.0}) {
      if (tilt_deg == 0 && roll_deg == 0) continue;  // the script's own grip, above
      const double t = tilt_deg * M_PI / 180;
      v.approach = std::cos(t) * axis + std::sin(t) * tilt_to;
      v.roll_rad = roll_deg * M_PI / 180;
      const ManoParams h = scripted_placement(model, object, action, v, surface, 1.5e-3);
      const HandPose pose = pose_hand(model, h);
      const double y = static_cast<double>(pose.vertices.col(1).minCoeff());
      if (y > best_y && (depth(pose) > allowed || !touches(pose))) continue;
      if (y >= kClearance) return h;
      if (y > best_y) best_y = y, best = h;
    }
  // None clears it (a low, small object): the highest, raised clear.
  best.transl[1] += static_cast<float>(kClearance - best_y);
  return best;
}

SyntheticClip render_synthetic_clip(const ObjectMesh& input, const std::string& noun,
                                    const HandModel& model, const cv::Mat& background,
                                    const SyntheticClipSettings& s) {
  SyntheticClip clip;
  clip.template_label = template_for(s.action);
  clip.noun = noun;
  // The object, centred on its box and standing on y = 0, longest side object_size_m.
  ObjectMesh object = input;
  const Eigen::RowVector3f lo = object.vertices.colwise().minCoeff(),
                           hi = object.vertices.colwise().maxCoeff();
  const float k = static_cast<float>(s.object_size_m) / std::max((hi - lo).maxCoeff(), 1e-9f);
  Eigen::RowVector3f base = 0.5f * (lo + hi);
  base.y() = lo.y();
  object.vertices = (object.vertices.rowwise() - base) * k;
  const ColorsXf texture = patchwork(object.vertices);
  clip.object = object;
  clip.object.colors.resize(texture.rows(), 3);
  for (Eigen::Index i = 0; i < texture.rows(); ++i)
    for (int c = 0; c < 3; ++c)
      clip.object.colors(i, c) =
          static_cast<std::uint8_t>(std::lround(255 * std::clamp(texture(i, c), 0.0f, 1.0f)));
  // Lifts keep the script's grip: grip_above_table's opened fingers changed the horse lift's
  // pairing (docs/reconstruction.md).
  const ManoParams contact = s.action == "push" || s.action == "spin"
                                 ? grip_above_table(model, object, "push")
                                 : scripted_placement(model, object, s.action);
  // Push and spin: the hand comes from the upper right (from the right alone, its thumb reached
  // the object's outline in the image two frames before touching it).
  const Eigen::Vector3d away = s.action == "push" || s.action == "spin"
                                   ? Eigen::Vector3d(0.28, 0.08, 0)
                                   : Eigen::Vector3d(0.03, 0.30, 0);
  clip.camera =
      PinholeCamera::look_at({0.0, 0.14, 0.42}, {0.0, 0.03, 0.0}, {0, 1, 0}, 45, s.width, s.height);
  cv::Mat bg;
  cv::resize(background, bg, {s.width, s.height}, 0, 0, cv::INTER_AREA);
  const Table table = make_table(0.4);
  const ObjectMesh sealed = seal_mesh(object);
  const MeshDistance surface(sealed.vertices.cast<double>(), sealed.faces);  // object frame
  const InsideTest inside(sealed.vertices, sealed.faces);                    // object frame
  // How deep (metres) a hand reaches into the object at pose (R, motion): the deepest hand
  // vertex inside (InsideTest's parity vote, as the penetration metric) from the surface.
  auto depth_in_object = [&](const ManoParams& h, const Eigen::Matrix3d& R,
                             const Eigen::Vector3d& motion) {
    const HandPose pose = pose_hand(model, h);
    double deepest = 0;
    for (Eigen::Index v = 0; v < pose.vertices.rows(); ++v) {
      const Eigen::Vector3d p =
          R.transpose() * (pose.vertices.row(v).cast<double>().transpose() - motion);
      if (inside.inside(p)) deepest = std::max(deepest, surface.closest(p).distance);
    }
    return deepest;
  };
  // The grip's own depth (scripted_placement walks it out to 2 mm; a little more on some meshes).
  const double grip_depth_m = std::max(
      2e-3, depth_in_object(contact, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> jitter(0.0, s.camera_jitter_deg * M_PI / 180.0);
  // Timeline (fractions of the clip): hand away, approach, contact (object moves), retreat, away.
  const int n = s.frames;
  auto phase = [&](int t) { return static_cast<double>(t) / (n - 1); };
  const double a0 = 0.22, a1 = 0.40, c1 = 0.66, r1 = 0.84;
  // The object's pose through the contact phase, w in [0, 1]: push slides it 4 cm to the
  // left, lift raises it 4 cm and sets it back, spin turns it 45 degrees about its vertical
  // axis, poke leaves it where it is. The hand moves with it while touching.
  auto object_pose = [&](double w, Eigen::Matrix3d& R, Eigen::Vector3d& motion) {
    R.setIdentity(), motion.setZero();
    if (s.action == "push") motion = {-0.04 * w, 0, 0};
    if (s.action == "lift") motion = {0, 0.04 * std::sin(M_PI * w), 0};
    if (s.action == "spin")
      R = Eigen::AngleAxisd(-w * M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  };
  for (int t = 0; t < n; ++t) {
    const double u = phase(t);
    double offset = 1.0;  // hand offset along `away`, 1 = far
    double w = 0;         // progress of the object's motion
    if (u < a0)
      offset = 1.0;
    else if (u < a1)
      offset = 1.0 - (u - a0) / (a1 - a0);  // linear: no lingering near the object
    else if (u < c1)
      offset = 0.0, w = (u - a1) / (c1 - a1);
    else if (u < r1)
      offset = (u - c1) / (r1 - c1), w = 1;
    else
      w = 1;
    Eigen::Matrix3d R;
    Eigen::Vector3d motion;
    object_pose(w, R, motion);
    // The hand keeps its grip on the moved object, and comes and goes along `away` in the
    // world (sideways in the image, so its approach and retreat show in the masks).
    // About the object's origin: x' = R x + motion.
    const ManoParams gripping = transform_hand(model, contact, R, motion);
    auto hand_at = [&](double o) {
      ManoParams h = gripping;
      for (int c = 0; c < 3; ++c)
        h.transl[static_cast<std::size_t>(c)] += static_cast<float>(o * away[c]);
      return h;
    };
    // A grip that wraps the object (a lift's fingers under a horse's belly) would drag the
    // fingers through it on the way in and out: such a frame's hand is moved further along
    // `away` (0.01 of it, 3 mm, at a time) until it is no deeper than the grip itself.
    ManoParams hand = hand_at(offset);
    while (offset > 0 && offset < 1 && depth_in_object(hand, R, motion) > grip_depth_m + 1e-4) {
      offset = std::min(1.0, offset + 0.01);
      hand = hand_at(offset);
    }
    clip.hand.push_back(hand);
    clip.object_offset_m.push_back(motion);
    clip.object_rotation.push_back(R);
    const HandPose pose = pose_hand(model, hand);
    PointsXf ov = ((object.vertices.cast<double>() * R.transpose()).rowwise() + motion.transpose())
                      .cast<float>();
    PinholeCamera cam = clip.camera;
    const Eigen::Matrix3d J = (Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(jitter(rng), Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    cam.R = J * cam.R;
    cam.t = J * cam.t;
    RenderMesh om;
    om.vertices = &ov;
    om.faces = &object.faces;
    om.vertex_colors = &texture;
    RenderMesh hm;
    hm.vertices = &pose.vertices;
    hm.faces = &model.faces;
    hm.color = {0.86f, 0.66f, 0.55f};
    RenderMesh tm;
    tm.vertices = &table.vertices;
    tm.faces = &table.faces;
    tm.vertex_colors = &table.colors;
    const RenderImages both = render(cam, {om, hm, tm});
    const RenderImages alone = render(cam, {om});
    clip.cameras.push_back(cam);
    clip.depth.push_back(both.depth);
    cv::Mat frame = bg.clone();
    both.color.copyTo(frame, both.mask);
    clip.frames.push_back(frame);
    clip.hand_masks.push_back((both.mesh_index == 1));
    clip.object_masks.push_back((both.mesh_index == 0));
    clip.object_amodal.push_back(alone.mask.clone());
    // Joints the camera cannot see: the surface at the joint's pixel is the object's (mesh 0)
    // or the table's (mesh 2) and nearer than the joint by more than 5 mm (a joint lies under
    // the skin, so the hand's own surface is not counted), or the joint is outside the image.
    std::array<bool, 21> hidden{};
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector3d X = pose.joints.row(j).cast<double>().transpose();
      const double z = (cam.R * X + cam.t).z();
      const Eigen::Vector2d p = cam.project(X);
      const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
      if (z <= 0 || u < 0 || v < 0 || u >= s.width || v >= s.height) {
        hidden[static_cast<std::size_t>(j)] = true;
        continue;
      }
      const int m = both.mesh_index.at<std::int16_t>(v, u);
      hidden[static_cast<std::size_t>(j)] =
          (m == 0 || m == 2) && both.depth.at<float>(v, u) < z - 5e-3;
    }
    clip.joint_hidden.push_back(hidden);
    // Ground-truth contact: some hand vertex within 2 mm of the (moved) object's surface,
    // queried in the object's own frame.
    bool touching = false;
    if (offset < 0.5)
      for (Eigen::Index v = 0; v < pose.vertices.rows() && !touching; ++v)
        touching =
            surface
                .closest(R.transpose() * (pose.vertices.row(v).cast<double>().transpose() - motion))
                .distance < 2e-3;
    if (touching) {
      if (clip.contact_first < 0) clip.contact_first = t;
      clip.contact_last = t;
    }
    AnnotatedFrame af;
    af.index = t;
    bool present = false;
    const Box2D hb = box_of(clip.hand_masks.back(), "hand", &present);
    if (present) af.boxes.push_back(hb);
    const Box2D ob = box_of(clip.object_masks.back(), noun, &present);
    if (present) af.boxes.push_back(ob);
    af.nr_instances = static_cast<int>(af.boxes.size());
    clip.boxes.frames.push_back(af);
  }
  return clip;
}

std::vector<std::string> write_synthetic_dataset(const SyntheticDatasetOptions& o) {
  if (o.mesh_files.empty() || o.background_files.empty())
    throw std::invalid_argument("synthetic dataset: needs meshes and backgrounds");
  if (o.first_clip < 0) throw std::invalid_argument("synthetic dataset: first_clip below 0");
  fs::create_directories(o.out_dir + "/videos");
  fs::create_directories(o.out_dir + "/gt");
  const HandModel model = load_hand_model(o.hand);
  std::vector<ObjectMesh> meshes;
  std::vector<std::string> nouns;
  for (const auto& f : o.mesh_files) {
    MeshLoadSettings load;
    load.drop_degenerate_faces = true;
    meshes.push_back(load_mesh_file(f, load));
    nouns.push_back(fs::path(f).stem().string());
  }
  std::vector<cv::Mat> backgrounds;
  for (const auto& f : o.background_files) {
    backgrounds.push_back(cv::imread(f, cv::IMREAD_COLOR));
    if (backgrounds.back().empty()) throw std::runtime_error("background " + f + ": cannot decode");
  }
  const std::vector<std::string> actions = {"push", "poke", "lift", "spin"};
  nlohmann::json labels = nlohmann::json::array(), boxes = nlohmann::json::object();
  std::vector<std::string> ids;
  const int fourcc = o.video_extension == ".avi"   ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                     : o.video_extension == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                                   : cv::VideoWriter::fourcc('v', 'p', '0', '9');
  for (int i = o.first_clip; i < o.first_clip + o.clips; ++i) {
    char id[32];
    std::snprintf(id, sizeof id, "synth-%05d", i);
    SyntheticClipSettings s = o.clip;
    s.action = actions[static_cast<std::size_t>(i) % actions.size()];
    s.seed = o.clip.seed * 1000003 + static_cast<std::uint64_t>(i);
    const std::size_t m = (static_cast<std::size_t>(i) / actions.size()) % meshes.size();
    SyntheticClip clip =
        render_synthetic_clip(meshes[m], nouns[m], model,
                              backgrounds[static_cast<std::size_t>(i) % backgrounds.size()], s);
    // What the camera and the segmenter would have given (input_profile.hpp; the oracle's
    // profile leaves both as rendered). The truth's masks go to gt/masks/.
    std::mt19937_64 input_rng(s.seed * 15485863 + 11);
    const double gain = o.inputs.exposure_sd > 0
                            ? std::max(0.3, 1 + std::normal_distribution<double>(
                                                    0, o.inputs.exposure_sd)(input_rng))
                            : 1.0;
    std::vector<cv::Mat> seen_hand = clip.hand_masks, seen_object = clip.object_masks;
    for (std::size_t t = 0; t < clip.frames.size(); ++t) {
      if (gain != 1.0 || o.inputs.blur_px > 0 || o.inputs.noise_level > 0)
        clip.frames[t] = camera_frame(clip.frames[t], gain, o.inputs, input_rng);
      seen_hand[t] = seen_hand[t].clone(), seen_object[t] = seen_object[t].clone();
      segmenter_masks(seen_hand[t], seen_object[t], o.inputs, input_rng);
    }
    const std::string video = o.out_dir + "/videos/" + id + o.video_extension;
    cv::VideoWriter w(video, cv::CAP_FFMPEG, fourcc, s.fps, {s.width, s.height});
    if (!w.isOpened())
      throw std::runtime_error("cannot write " + video + " with OpenCV's FFmpeg backend");
    for (const auto& f : clip.frames) w.write(f);
    w.release();
    const std::string mdir = o.out_dir + "/masks/" + id, tdir = o.out_dir + "/gt/masks/" + id;
    fs::create_directories(mdir);
    fs::create_directories(tdir);
    nlohmann::json frames = nlohmann::json::array();
    for (int t = 0; t < s.frames; ++t) {
      const auto f = static_cast<std::size_t>(t);
      char name[48];
      std::snprintf(name, sizeof name, "/%05d_hand.png", t);
      cv::imwrite(mdir + name, seen_hand[f]);
      cv::imwrite(tdir + name, clip.hand_masks[f]);
      std::snprintf(name, sizeof name, "/%05d_object.png", t);
      cv::imwrite(mdir + name, seen_object[f]);
      cv::imwrite(tdir + name, clip.object_masks[f]);
      std::snprintf(name, sizeof name, "/%05d_object_amodal.png", t);
      cv::imwrite(tdir + name, clip.object_amodal[f]);
      const auto& af = clip.boxes.frames[static_cast<std::size_t>(t)];
      nlohmann::json labs = nlohmann::json::array();
      for (const auto& b : af.boxes)
        labs.push_back({{"box2d", {{"x1", b.x1}, {"y1", b.y1}, {"x2", b.x2}, {"y2", b.y2}}},
                        {"category", b.category},
                        {"standard_category", b.is_hand() ? "hand" : "0000"}});
      char fname[48];
      std::snprintf(fname, sizeof fname, "%s/%04d.jpg", id, t + 1);
      frames.push_back({{"name", fname},
                        {"gt_placeholders", {clip.noun}},
                        {"nr_instances", af.nr_instances},
                        {"labels", labs}});
    }
    boxes[id] = frames;
    labels.push_back({{"id", id},
                      {"label", short_caption(clip.template_label, {clip.noun})},
                      {"template", clip.template_label},
                      {"placeholders", {clip.noun}}});
    nlohmann::json gt;
    gt["action"] = s.action;
    gt["fps"] = s.fps;
    gt["frames"] = s.frames;
    gt["contact_first"] = clip.contact_first;
    gt["contact_last"] = clip.contact_last;
    gt["camera"] = {{"fx", clip.camera.fx},
                    {"fy", clip.camera.fy},
                    {"cx", clip.camera.cx},
                    {"cy", clip.camera.cy},
                    {"width", s.width},
                    {"height", s.height},
                    {"R",
                     {clip.camera.R(0, 0), clip.camera.R(0, 1), clip.camera.R(0, 2),
                      clip.camera.R(1, 0), clip.camera.R(1, 1), clip.camera.R(1, 2),
                      clip.camera.R(2, 0), clip.camera.R(2, 1), clip.camera.R(2, 2)}},
                    {"t", {clip.camera.t[0], clip.camera.t[1], clip.camera.t[2]}}};
    nlohmann::json per = nlohmann::json::array();
    for (int t = 0; t < s.frames; ++t) {
      const auto& h = clip.hand[static_cast<std::size_t>(t)];
      const Eigen::Matrix3d& R = clip.object_rotation[static_cast<std::size_t>(t)];
      per.push_back(
          {{"object_offset_m",
            {clip.object_offset_m[static_cast<std::size_t>(t)][0],
             clip.object_offset_m[static_cast<std::size_t>(t)][1],
             clip.object_offset_m[static_cast<std::size_t>(t)][2]}},
           {"object_R",
            {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)}},
           {"hand_pose", h.hand_pose},
           {"global_rot", h.global_rot},
           {"transl", h.transl},
           {"beta", h.beta},
           {"joints_hidden", clip.joint_hidden[static_cast<std::size_t>(t)]}});
    }
    gt["per_frame"] = per;
    gt["camera_jitter_deg"] = s.camera_jitter_deg;
    gt["inputs"] = settings_to_json(o.inputs);
    if (o.adapter_files) {
      AdapterNoise noise;
      noise.joint_deg = o.hand_noise_deg;
      noise.transl_m = o.hand_noise_m;
      noise.keypoint_px = o.keypoint_noise_px;
      noise.hidden_keypoint_px =
          o.inputs.hidden_keypoint_px > 0 ? o.inputs.hidden_keypoint_px : o.keypoint_noise_px;
      gt["adapters"] = write_adapter_files(o.out_dir, id, clip, model, noise, o.inputs, s.seed);
    }
    std::ofstream(o.out_dir + "/gt/" + id + ".json") << gt.dump(1);
    ids.push_back(id);
  }
  std::ofstream(o.out_dir + "/labels.json") << labels.dump(1);
  std::ofstream(o.out_dir + "/boxes.json") << boxes.dump();
  return ids;
}

std::vector<std::string> open_clip_meshes() {
  std::vector<std::string> out;
  for (const char* m : {"bunny_viz.ply", "cat.3ds", "horse.3ds"})
    out.push_back(data_path(std::string("open/meshes/") + m));
  return out;
}

}  // namespace freehoi
