// Captions: the coarse SSC (the SSv2 template with the object noun filled in) and the fine DSC
// fields of paper §3.3.
#pragma once
#include <string>
#include <vector>

namespace freehoi {

struct Captions {
  static constexpr const char* kName = "Captions";
  static constexpr int kVersion = 2;  // 2: dsc_source, dsc_rejection

  std::string ssc;
  std::string dsc_obj_category;
  std::string dsc_general;
  std::string dsc_physical;
  std::vector<std::string> dsc_hand_contact;  // hand parts in contact, in words
  std::string dsc_obj_contact;
  // Where the DSC came from: "vlm answer" or "rule-based default" (systems/caption/dsc.hpp).
  std::string dsc_source;
  // Why a VLM answer was refused (validate_dsc), "" when none was given or it was kept.
  std::string dsc_rejection;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("ssc", s.ssc, "");
    v("dsc_obj_category", s.dsc_obj_category, "");
    v("dsc_general", s.dsc_general, "");
    v("dsc_physical", s.dsc_physical, "");
    v("dsc_hand_contact", s.dsc_hand_contact, "");
    v("dsc_obj_contact", s.dsc_obj_contact, "");
    v("dsc_source", s.dsc_source, "");
    v("dsc_rejection", s.dsc_rejection, "");
  }
};

}  // namespace freehoi
