// Stage 1, the object (paper §3.2 and appendix "Estimation of Object Elevations"): the
// elevation at which the reference view of the canonical mesh (instantmesh_frame.hpp) looks
// like the object-only frame I_ref. The mesh is rendered at 11 elevations over [-40, 60]
// degrees, then at 21 over [best - 10, best + 10]; each render and I_ref are aligned (cropped
// to the square around their object mask, resized to size x size, background grey) and the
// elevation of the lowest pixel-wise mean squared error (RGB in 0..1) is kept.
//
// The paper filters reconstructions by CLIP similarity; here a named stand-in scores the best
// render instead: the IoU of the two aligned masks, and two colour figures, the agreement
// 1 - RMSE (inside the masks' union) and the correlation of the colours where both masks are
// (pooled over the channels, each channel's mean taken out, so an exposure change keeps it).
// A reconstruction below `min_iou` is a Geometric Reconstruction Failure, and so is one whose
// mesh has colours (an image-to-3D model's, projected from its input) correlating with I_ref's
// below `min_colour_correlation`. A mesh without colours (grey, or one colour) or a plain object
// (its colours' spread below `min_colour_spread`) is judged by its silhouette alone. A score
// file replaces both (the CLIP score of the --object-scores adapter).
#pragma once

#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "components/object_mesh.hpp"

namespace freehoi {

struct ElevationSearchSettings {
  double lo_deg = -40;
  double hi_deg = 60;
  int coarse = 11;
  int fine = 21;
  double fine_half_deg = 10;
  int size = 96;         // side of the aligned images, pixels
  double min_iou = 0.6;  // stand-in quality threshold
  // With a coloured mesh: the best render's colour correlation with I_ref below this is a
  // Geometric Reconstruction Failure (docs/reconstruction.md gives the measurement that chose
  // it); not judged where either side's colours spread less than min_colour_spread (0..1).
  double min_colour_correlation = 0.3;
  double min_colour_spread = 0.03;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("lo_deg", s.lo_deg, "deg: lowest elevation searched");
    v("hi_deg", s.hi_deg, "deg: highest elevation searched");
    v("coarse", s.coarse, "elevations tried on the coarse grid");
    v("fine", s.fine, "elevations tried around the best coarse one");
    v("fine_half_deg", s.fine_half_deg, "deg: half-width of the fine grid");
    v("size", s.size, "side of the aligned images, pixels");
    v("min_iou", s.min_iou, "stand-in quality threshold");
    v("min_colour_correlation", s.min_colour_correlation,
      "a coloured mesh's colour correlation with I_ref below this: Geometric Reconstruction "
      "Failure");
    v("min_colour_spread", s.min_colour_spread,
      "colours (0..1) spreading less than this (standard deviation) are not compared");
  }
};

struct ElevationResult {
  double elevation_deg = 0;
  double mse = 0;               // at the chosen elevation
  double silhouette_iou = 0;    // stand-in score, aligned masks
  double colour_agreement = 0;  // 1 - RMSE inside the masks' union
  // Pearson's correlation of the colours where both masks are, -1..1; NaN: too plain to compare
  double colour_correlation = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> coarse_deg, coarse_mse, fine_deg, fine_mse;
};

// canonical: the mesh in InstantMesh's frame with vertex colours (grey when it has none).
// ref_bgr, ref_mask: the reference frame and its object mask (CV_8UC3, CV_8U). Throws
// std::invalid_argument for an empty mask.
ElevationResult search_elevation(const ObjectMesh& canonical, const cv::Mat& ref_bgr,
                                 const cv::Mat& ref_mask, const ElevationSearchSettings& s = {});

// The mesh has vertex colours, and they are not all one colour.
bool has_colours(const ObjectMesh& mesh);

// The colour half of the stand-in score: the mesh has colours, the best render's colours and
// I_ref's could be compared, and they correlate less than s.min_colour_correlation.
bool colours_disagree(const ElevationResult& r, const ObjectMesh& canonical,
                      const ElevationSearchSettings& s);

}  // namespace freehoi
