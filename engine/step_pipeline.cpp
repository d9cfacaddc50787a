#include "engine/step_pipeline.hpp"

#include <algorithm>

namespace freehoi {

namespace {

bool has(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

// a and b touch common shared state and one of them writes it.
bool conflict(const StepSystemDecl& a, const StepSystemDecl& b) {
  for (const std::string& w : a.writes)
    if (has(b.reads, w) || has(b.writes, w)) return true;
  for (const std::string& w : b.writes)
    if (has(a.reads, w)) return true;
  return false;
}

}  // namespace

std::vector<StepStage> plan_step_stages(const std::vector<StepSystemDecl>& systems) {
  std::vector<StepStage> stages;
  for (std::size_t i = 0; i < systems.size(); ++i) {
    // The earliest stage this system conflicts with: it and every later stage become one.
    std::size_t join = stages.size();
    for (std::size_t s = 0; s < stages.size() && join == stages.size(); ++s)
      for (std::size_t j : stages[s].systems)
        if (conflict(systems[j], systems[i])) {
          join = s;
          break;
        }
    if (join == stages.size()) {
      stages.push_back({{i}, false});
    } else {
      for (std::size_t s = join + 1; s < stages.size(); ++s)
        stages[join].systems.insert(stages[join].systems.end(), stages[s].systems.begin(),
                                    stages[s].systems.end());
      stages.resize(join + 1);
      stages[join].systems.push_back(i);
    }
  }
  for (StepStage& st : stages)
    st.parallel = std::all_of(st.systems.begin(), st.systems.end(),
                              [&](std::size_t j) { return systems[j].writes.empty(); });
  return stages;
}

}  // namespace freehoi
