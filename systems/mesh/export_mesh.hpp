// Writing an ObjectMesh to OBJ, PLY or GLB with assimp's exporter.
#pragma once

#include <string>

#include "components/object_mesh.hpp"

namespace freehoi {

// format: "obj", "ply" or "glb". Throws std::runtime_error with assimp's message on failure.
void export_mesh_file(const ObjectMesh& mesh, const std::string& path, const std::string& format);

}  // namespace freehoi
