#include "cli/import_report.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/print.hpp"
#include "graphs/import_meshes.hpp"

namespace freehoi {

void add_import_flags(CLI::App& c, MeshLoadSettings& load, SamplePointsSettings& sample) {
  c.add_option("--points", sample.num_points, "N_O surface points per object");
  c.add_option("--seed", sample.seed, "sampling seed");
  c.add_option("--unit-scale", load.unit_scale_m, "metres per file unit");
  c.add_flag("--drop-degenerate", load.drop_degenerate_faces,
             "drop zero-area faces instead of failing the mesh");
}

int report_import(const ImportMeshesResult& r, const std::string& store) {
  std::printf(
      "import-meshes: %zu mesh files, %zu already in the store, %zu written (%zu failed)%s\n",
      r.found, r.skipped, r.written, r.failed, r.interrupted ? ", INTERRUPTED" : "");
  print_duplicates(r.duplicates);
  return r.interrupted ? report_interrupted(store) : 0;
}

}  // namespace freehoi
