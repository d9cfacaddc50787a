#include "systems/mesh/import_mesh.hpp"

#include <nlohmann/json.hpp>

#include "engine/source_file.hpp"

namespace freehoi {

System make_import_mesh_system(const MeshLoadSettings& settings) {
  System s = make_system("import_mesh", [settings](const SourceFile& src, ObjectMesh& mesh) {
    mesh = load_mesh_file(src.path, settings);  // validated, errors naming the file
  });
  s.version = "1";
  s.settings = {{"unit_scale_m", settings.unit_scale_m},
                {"drop_degenerate_faces", settings.drop_degenerate_faces}};
  return s;
}

}  // namespace freehoi
