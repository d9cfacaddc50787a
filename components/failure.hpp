// Failure: why a sample could not be processed. The run goes on; a failed entity keeps the
// components that systems not downstream of the failure produced.
#pragma once
#include <string>

namespace freehoi {

struct Failure {
  static constexpr const char* kName = "Failure";
  static constexpr int kVersion = 1;

  std::string system;   // the system that threw
  std::string message;  // names the entity, the component and what is wrong

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("system", s.system, "");
    v("message", s.message, "");
  }
};

}  // namespace freehoi
