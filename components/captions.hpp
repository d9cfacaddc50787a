// Captions: the coarse SSC (the SSv2 template with the object noun filled in) and the fine DSC
// fields of paper §3.3.
#pragma once
#include <string>
#include <vector>

namespace freehoi {

struct Captions {
  static constexpr const char* kName = "Captions";
  static constexpr int kVersion = 1;

  std::string ssc;
  std::string dsc_obj_category;
  std::string dsc_general;
  std::string dsc_physical;
  std::vector<std::string> dsc_hand_contact;  // hand parts in contact, in words
  std::string dsc_obj_contact;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("ssc", s.ssc, "");
    v("dsc_obj_category", s.dsc_obj_category, "");
    v("dsc_general", s.dsc_general, "");
    v("dsc_physical", s.dsc_physical, "");
    v("dsc_hand_contact", s.dsc_hand_contact, "");
    v("dsc_obj_contact", s.dsc_obj_contact, "");
  }
};

}  // namespace freehoi
