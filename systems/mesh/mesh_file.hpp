// Reading object meshes from files (assimp: OBJ, PLY, STL, glTF/GLB, FBX, 3DS, OFF, ...) and
// checking that they are usable.
#pragma once

#include <string>
#include <vector>

#include "components/object_mesh.hpp"

namespace freehoi {

struct MeshLoadSettings {
  // Metres per source unit (1 = the file is in metres; 0.001 for millimetres).
  float unit_scale_m = 1.0f;
  // Faces with a repeated vertex or zero area: false = the mesh fails validation, true = they
  // are dropped and counted.
  bool drop_degenerate_faces = false;
  // false: the mesh as read, unvalidated (for tests and tools that look at broken files).
  bool validate = true;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("unit_scale_m", s.unit_scale_m, "m per file unit (0.001 for millimetres)");
    v("drop_degenerate_faces", s.drop_degenerate_faces, "drop zero-area faces, else fail");
  }
};

// File extensions (lower case, with the dot) that import-meshes picks up.
const std::vector<std::string>& mesh_file_extensions();

// Loads every triangle of every mesh in the file, node transforms applied, into one mesh;
// points and lines are ignored; then validates it (validate_mesh, after dropping degenerate
// faces when the settings ask). This is how every mesh file enters freehoi (import-meshes,
// reconstruct --meshes, synth-clips), so each refuses the same files with the same words.
// Throws ComponentError("ObjectMesh", "PATH: problem") when assimp cannot read the file, it
// holds no triangles, an OBJ coordinate is "nan" or "inf" (which assimp would read as 0), or
// the mesh fails validation. `dropped_faces`, when given, receives how many degenerate faces
// were dropped.
ObjectMesh load_mesh_file(const std::string& path, const MeshLoadSettings& settings,
                          std::size_t* dropped_faces = nullptr);

// Throws ComponentError("ObjectMesh", ...) naming the first problem: no vertices or faces, a
// NaN or infinite vertex, a face index out of range, a degenerate face (repeated index or zero
// area), or colours that do not match the vertices.
void validate_mesh(const ObjectMesh& mesh);

// Removes degenerate faces (as validate_mesh defines them); returns how many.
std::size_t drop_degenerate_faces(ObjectMesh& mesh);

}  // namespace freehoi
