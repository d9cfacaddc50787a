#include "systems/mesh/import_mesh.hpp"

#include <nlohmann/json.hpp>

#include "engine/source_file.hpp"

namespace freehoi {

System make_import_mesh_system(const MeshLoadSettings& settings) {
  System s = make_system("import_mesh", [settings](const SourceFile& src, ObjectMesh& mesh) {
    mesh = load_mesh_file(src.path, settings);  // validated, errors naming the file
  });
  s.version = "1";
  s.settings = settings_to_json(settings);
  return s;
}

}  // namespace freehoi
