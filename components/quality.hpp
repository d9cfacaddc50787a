// Quality: measurements a stage made about a sample that later filters may use.
#pragma once
#include <limits>
#include <string>
#include <vector>

namespace freehoi {

struct Quality {
  static constexpr const char* kName = "Quality";
  static constexpr int kVersion = 1;

  std::vector<std::string> names;  // what was measured, e.g. "surface_area_m2"
  std::vector<double> values;      // value of each, units in the name

  void set(const std::string& name, double value) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) {
        values[i] = value;
        return;
      }
    names.push_back(name);
    values.push_back(value);
  }
  // The value of `name`, or NaN when it was not measured.
  double get(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[i];
    return std::numeric_limits<double>::quiet_NaN();
  }

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("names", s.names, "");
    v("values", s.values, "see names");
  }
};

}  // namespace freehoi
