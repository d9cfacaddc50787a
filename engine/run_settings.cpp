#include "engine/run_settings.hpp"

#include <tbb/task_arena.h>

namespace freehoi {

int RunSettings::worker_threads() const {
  return threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
}

}  // namespace freehoi
