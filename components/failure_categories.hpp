// The categories a Failure's `category` field takes in freehoi's stores (engine/failure.hpp):
// the paper's failure categories for the reconstruction (appendix), and the construction
// front end's two. Reports count failures by this field, never by which system failed.
#pragma once

namespace freehoi {

// Construction front end (freehoi construct, build-dataset's first half).
inline constexpr const char* kClipFiltered = "Filtered (clip selection)";  // a filter step
inline constexpr const char* kNoO2hoiPair = "No O2HOI pair";  // no frame pair passed the rule
// Reconstruction (the paper's appendix).
inline constexpr const char* kGeometricFailure = "Geometric Reconstruction Failure";
inline constexpr const char* kPoseFailure = "Pose Estimation Failure";
inline constexpr const char* kNonInteractive = "Non-Interactive";
// Anything else: an unreadable input, an exception a system did not classify.
inline constexpr const char* kOtherFailure = "Other";

}  // namespace freehoi
