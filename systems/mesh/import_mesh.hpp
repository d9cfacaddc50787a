// The import_mesh system: SourceFile -> ObjectMesh (assimp load, then validate_mesh).
#pragma once

#include "engine/system.hpp"
#include "systems/mesh/mesh_file.hpp"

namespace freehoi {

System make_import_mesh_system(const MeshLoadSettings& settings);

}  // namespace freehoi
