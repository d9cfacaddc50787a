// What import-meshes and demo share: the flags of mesh loading and point sampling, and the
// import's report.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace freehoi {

struct ImportMeshesResult;
struct MeshLoadSettings;
struct SamplePointsSettings;

void add_import_flags(CLI::App& cmd, MeshLoadSettings& load, SamplePointsSettings& sample);

// Prints the counts (and what was not stored); the exit status (130 when interrupted).
int report_import(const ImportMeshesResult& result, const std::string& store);

}  // namespace freehoi
