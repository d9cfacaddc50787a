// Synthetic clips with ground truth, rendered with freehoi's rasterizer: a real open mesh
// standing on a tiled table in front of a real photo (OpenCV's sample images), the built-in
// hand entering, touching it (poke, push, lift or spin, as scripted_placement places it), the
// object moving as the action implies (push: 4 cm to the left; lift: up 4 cm and back; spin:
// turned 45 degrees about its vertical axis (its right side towards the camera), the hand turning
// with it; poke: still), the hand leaving; per-frame camera jitter. The hand comes and goes along
// a straight line with its grip; where that line would take it deeper into the object than the
// grip itself (a lift's fingers under the horse's belly), the frame's hand is moved further out
// along it, so no frame's true hand passes through the object. The object carries a patchwork
// texture so feature matching has something to find. No push's or spin's hand goes
// under the table (grip_above_table); joints the object or table hides are marked (joint_hidden).
// Ground truth: visible hand and object masks, the amodal object mask, boxes, the camera, the
// object pose and hand parameters per frame, and the contact frames (some hand vertex within 2 mm
// of the object's surface, unsigned: open meshes have no inside).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/render/camera.hpp"
#include "systems/synth/input_profile.hpp"
#include "systems/video/annotations.hpp"

namespace freehoi {

struct SyntheticClipSettings {
  std::string action = "push";  // poke, push, lift, spin
  int width = 320;
  int height = 240;
  int frames = 48;
  double fps = 12;
  double object_size_m = 0.10;     // the object is rescaled so its longest side is this
  double camera_jitter_deg = 0.2;  // per-frame random camera rotation, degrees
  std::uint64_t seed = 0;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("action", s.action, "poke, push, lift, spin");
    v("width", s.width, "px");
    v("height", s.height, "px");
    v("frames", s.frames, "frames per clip");
    v("fps", s.fps, "frames per second");
    v("object_size_m", s.object_size_m, "the object is rescaled so its longest side is this");
    v("camera_jitter_deg", s.camera_jitter_deg, "per-frame random camera rotation, degrees");
    v("seed", s.seed, "seed of the clips (with the clip index)");
  }
};

struct SyntheticClip {
  std::vector<cv::Mat> frames;                                   // BGR
  std::vector<cv::Mat> hand_masks, object_masks, object_amodal;  // CV_8U 0/255
  ClipBoxes boxes;  // Something-Else-style boxes from the visible masks
  // ground-truth contact frames
  int contact_first = -1;
  int contact_last = -1;
  PinholeCamera camera;  // nominal camera (jitter excluded)
  // Object pose per frame: world = object_rotation * p + object_offset_m (p in the object's
  // rest frame: centred, standing on y = 0, longest side object_size_m).
  std::vector<Eigen::Vector3d> object_offset_m;
  std::vector<Eigen::Matrix3d> object_rotation;
  std::vector<ManoParams> hand;        // hand parameters per frame
  std::vector<PinholeCamera> cameras;  // per frame, jitter included
  // Per frame, the 21 joints (OpenPose order) hidden from the camera by the object or the
  // table, or outside the image.
  std::vector<std::array<bool, 21>> joint_hidden;
  std::vector<cv::Mat> depth;  // per frame, CV_32F camera z in metres, 0 = nothing
  // The object in its rest frame (centred on its box, standing on y = 0, longest side
  // object_size_m), with the patchwork texture as vertex colours.
  ObjectMesh object;
  std::string template_label, noun;
};

// The truth obeys the table (y = 0): the grip of `action` (scripted_placement: poke, push or
// lift) on `object` (rest frame, standing on y = 0) with no hand vertex more than 0.5 mm under the
// table top. scripted_placement knows only the object: a push against a low object's side put
// 54-61 % of the hand under the table. Where the script's grip goes under, the nearest variation
// that clears it: the approach tilted (a push: up by 20, 35, 50 degrees; from above: towards the
// camera) and the hand rolled about it (30-degree steps), in that order; a variation must keep
// its palm (a poke: any vertex) within 3 mm of the object and reach no deeper than 2 mm into it.
// If none clears the table, the highest is raised clear of it. render_synthetic_clip uses it
// for pushes and spins; lifts keep the script's grip (the horse's fingers reach 13 mm into the
// table under its belly).
ManoParams grip_above_table(const HandModel& model, const ObjectMesh& object,
                            const std::string& action);

// object: metres (it is centred and rescaled here); background: any BGR image (resized).
SyntheticClip render_synthetic_clip(const ObjectMesh& object, const std::string& noun,
                                    const HandModel& hand, const cv::Mat& background,
                                    const SyntheticClipSettings& settings);

struct SyntheticDatasetOptions {
  std::string out_dir = "out/synthetic-clips";
  std::vector<std::string> mesh_files;        // objects (cycled)
  std::vector<std::string> background_files;  // photos (cycled)
  std::string hand = "builtin-right";
  int clips = 12;
  // The first clip's index: clips first_clip .. first_clip + clips - 1 are written, each the
  // same as in a run from 0 (a clip's randomness comes from its index and clip.seed only).
  int first_clip = 0;
  SyntheticClipSettings clip;
  std::string video_extension = ".webm";  // .webm (VP9), .mp4 (MPEG-4) or .avi (MJPG)
  // The inputs of the reconstruction adapters (adapter_files.hpp): the object mesh in
  // InstantMesh's canonical frame, HaMeR-format hands, OpenPose keypoints, depth maps.
  bool adapter_files = true;
  double hand_noise_deg = 10;    // HaMeR stand-in: rotation noise per joint (and global), deg
  double hand_noise_m = 0.02;    // HaMeR stand-in: translation noise, metres
  double keypoint_noise_px = 2;  // OpenPose stand-in: 2D keypoint noise (sd), pixels
  // The real tools' errors in the video, masks/ and the adapters' inputs (input_profile.hpp).
  InputProfile inputs = input_profile("realistic");

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("out_dir", s.out_dir, "output directory");
    v("mesh_files", s.mesh_files, "objects (cycled)");
    v("background_files", s.background_files, "photos (cycled)");
    v("hand", s.hand, "hand model");
    v("clips", s.clips, "number of clips");
    v("first_clip", s.first_clip, "index of the first clip written");
    v("clip", s.clip, "");
    v("video_extension", s.video_extension, ".webm (VP9), .mp4 (MPEG-4) or .avi (MJPG)");
    v("adapter_files", s.adapter_files,
      "write the adapters' inputs (meshes/, hamer/, openpose/, depth/)");
    v("hand_noise_deg", s.hand_noise_deg,
      "HaMeR stand-in: rotation noise per joint (and global), deg");
    v("hand_noise_m", s.hand_noise_m, "HaMeR stand-in: translation noise, metres");
    v("keypoint_noise_px", s.keypoint_noise_px,
      "OpenPose stand-in: 2D keypoint noise (sd), pixels");
    v("inputs", s.inputs, "the inputs' error model (--inputs oracle|realistic sets it)");
  }
};

// Writes OUT/videos/<id><ext>, OUT/labels.json (SSv2 format), OUT/boxes.json (Something-Else
// format), OUT/masks/<id>/<frame>_{hand,object}.png (what the segmenter gives: the truth with
// the profile's errors), OUT/gt/<id>.json, the true masks OUT/gt/masks/<id>/<frame>_{hand,
// object,object_amodal}.png and, with
// adapter_files, the reconstruction adapters' inputs (adapter_files.hpp).
// Returns the video ids.
std::vector<std::string> write_synthetic_dataset(const SyntheticDatasetOptions& options);

// The bundled open meshes synthetic clips use by default (data/open/meshes: bunny_viz.ply,
// cat.3ds, horse.3ds), as paths.
std::vector<std::string> open_clip_meshes();

}  // namespace freehoi
