// Failure: why a sample could not be processed. The run goes on; a failed entity keeps the
// components that systems not downstream of the failure produced. Every part of the reason is
// its own field, so tools select and count failures without parsing text:
//   system     the system that gave up (or the graph step, e.g. "store" for a duplicate key)
//   component  the component that was unusable ("" when the failure is not about one)
//   message    what is wrong, for people (no entity id or system name in it; failure_line()
//              puts those together)
//   category   a coarse class a product defines (the paper's failure categories, or a filter
//              step's name); "" when none
//   detail     JSON object text with machine-readable specifics, e.g. {"step": 4} ("{}" if none)
#pragma once
#include <string>

#include "engine/entity.hpp"

namespace freehoi {

struct Failure {
  static constexpr const char* kName = "Failure";
  static constexpr int kVersion = 2;  // 2: component, category and detail fields

  std::string system;
  std::string component;
  std::string message;
  std::string category;
  std::string detail = "{}";

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("system", s.system, "");
    v("component", s.component, "");
    v("message", s.message, "");
    v("category", s.category, "");
    v("detail", s.detail, "json");
  }
};

// "entity ID (KEY): SYSTEM: COMPONENT: MESSAGE" (parts that are empty are left out).
std::string failure_line(EntityId id, const std::string& source_key, const Failure& failure);

}  // namespace freehoi
