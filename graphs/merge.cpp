#include "graphs/merge.hpp"

#include "components/catalog.hpp"

namespace freehoi {

MergeResult merge_parts(const MergeOptions& options) {
  return merge_stores(options, component_catalog());
}

}  // namespace freehoi
