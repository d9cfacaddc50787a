// libFuzzer target: mesh import (systems/mesh/mesh_file.hpp, assimp underneath). The first byte
// picks the file's extension (OBJ, PLY, OFF, STL); a file must load into a mesh that passes
// validate_mesh, or be refused with an exception, never crash.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "systems/mesh/mesh_file.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".obj", ".ply", ".off", ".stl"};
  const std::string name = std::string("mesh") + kExtensions[data[0] % 4];
  const std::string path = freehoi::fuzz::write_input(name, data + 1, size - 1);
  freehoi::MeshLoadSettings settings;
  settings.drop_degenerate_faces = (data[0] / 4) % 2 == 1;
  try {
    const freehoi::ObjectMesh mesh = freehoi::load_mesh_file(path, settings);
    freehoi::validate_mesh(mesh);
  } catch (const std::exception&) {
  }
  return 0;
}
