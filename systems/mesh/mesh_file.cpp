#include "systems/mesh/mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/system.hpp"
#include "engine/utf8.hpp"

namespace freehoi {

const std::vector<std::string>& mesh_file_extensions() {
  static const std::vector<std::string> kExt = {".obj", ".ply", ".stl", ".glb", ".gltf",
                                                ".fbx", ".3ds", ".off", ".dae"};
  return kExt;
}

namespace {

[[noreturn]] void bad(const std::string& what) { throw ComponentError("ObjectMesh", what); }

// Twice the area of face f (cross product norm), in m^2.
double double_area(const ObjectMesh& m, Eigen::Index f) {
  const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)).cast<double>().transpose();
  const Eigen::Vector3d b = m.vertices.row(m.faces(f, 1)).cast<double>().transpose();
  const Eigen::Vector3d c = m.vertices.row(m.faces(f, 2)).cast<double>().transpose();
  return (b - a).cross(c - a).norm();
}

bool degenerate(const ObjectMesh& m, Eigen::Index f) {
  const auto i = m.faces(f, 0), j = m.faces(f, 1), k = m.faces(f, 2);
  return i == j || j == k || i == k || double_area(m, f) <= 0.0;
}

// assimp 5.2.5's PLY reader loops forever on a header that never reaches end_header (found by
// tests/fuzz/fuzz_mesh_import: tests/fuzz/regressions/mesh_import), so the header is checked
// here first: "ply", then end_header within 64 KiB (other header lines are not checked: real
// files hold free text there, e.g. wuson.ply's "Created by ..."). Hand-written because the fix
// belongs in assimp and no kept library validates PLY headers alone.
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad("cannot open " + path);
  std::string line;
  std::size_t bytes = 0;
  for (int n = 0; std::getline(in, line) && bytes < 65536; ++n) {
    bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 0) {
      if (line != "ply") bad(path + ": not a PLY file (its first line is not \"ply\")");
      continue;
    }
    if (line == "end_header") return;
  }
  bad(path + ": PLY header without end_header in its first 64 KiB");
}

// assimp 5.2.5's OBJ reader reads a coordinate "nan" or "inf" as 0, so such a vertex would
// pass validate_mesh as a point at the origin: the text of every "v" line is checked here.
// Hand-written because assimp has no strict mode for this and the format is one line a vertex.
void check_obj_coordinates(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad("cannot open " + path);
  std::string line;
  std::size_t vertex = 0;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    std::istringstream words(line.substr(2));
    std::string w;
    for (int k = 0; k < 3 && words >> w; ++k) {
      const double x = std::strtod(w.c_str(), nullptr);
      if (!std::isfinite(x))
        bad(path + ": line " + std::to_string(n) + ": vertex " + std::to_string(vertex) +
            (std::isnan(x) ? " has a NaN coordinate ('" : " has an infinite coordinate ('") +
            utf8_prefix(w, 32) + "')");
    }
    ++vertex;
  }
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

ObjectMesh load_mesh_file(const std::string& path, const MeshLoadSettings& settings,
                          std::size_t* dropped_faces) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") check_ply_header(path);
  if (ext == ".obj") check_obj_coordinates(path);
  Assimp::Importer importer;
  // Points and lines are removed so that only triangles remain; PreTransformVertices bakes the
  // node hierarchy's transforms into the vertices. No step that would hide problems
  // (FindInvalidData, FindDegenerates) is enabled: validate_mesh reports them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Read and validated first, post-processed second: assimp 5.2.5's triangulation aborts the
  // process (ai_assert) on a face with no indices, which a truncated PLY face list yields
  // (found by tests/fuzz/fuzz_mesh_import: tests/fuzz/regressions/mesh_import), so such files
  // are refused before it runs.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (!scene) bad(std::string("cannot read ") + path + ": " + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      if (scene->mMeshes[m]->mFaces[f].mNumIndices == 0)
        bad(path + ": face " + std::to_string(f) + " of mesh " + std::to_string(m) +
            " has no vertices (a truncated face list?)");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (!scene) bad(std::string("cannot read ") + path + ": " + importer.GetErrorString());
  std::size_t nv = 0, nf = 0;
  bool colors = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    nv += mesh->mNumVertices;
    nf += mesh->mNumFaces;
    colors |= mesh->HasVertexColors(0);
  }
  if (nv == 0 || nf == 0) bad(path + " holds no triangles");
  ObjectMesh out;
  out.vertices.resize(static_cast<Eigen::Index>(nv), 3);
  out.faces.resize(static_cast<Eigen::Index>(nf), 3);
  if (colors) out.colors.setConstant(static_cast<Eigen::Index>(nv), 3, 255);
  Eigen::Index v0 = 0, f0 = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      out.vertices.row(v0 + v) << p.x * settings.unit_scale_m, p.y * settings.unit_scale_m,
          p.z * settings.unit_scale_m;
      if (colors && mesh->HasVertexColors(0)) {
        const aiColor4D& c = mesh->mColors[0][v];
        auto to8 = [](float x) {
          return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.f, 1.f) * 255.f));
        };
        out.colors.row(v0 + v) << to8(c.r), to8(c.g), to8(c.b);
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3)
        bad(path + ": face " + std::to_string(f0 + f) + " is not a triangle");
      for (int k = 0; k < 3; ++k)
        out.faces(f0 + f, k) = static_cast<std::int32_t>(v0 + face.mIndices[k]);
    }
    v0 += mesh->mNumVertices;
    f0 += mesh->mNumFaces;
  }
  std::size_t dropped = 0;
  if (settings.drop_degenerate_faces) dropped = drop_degenerate_faces(out);
  if (dropped_faces) *dropped_faces = dropped;
  if (!settings.validate) return out;
  try {
    validate_mesh(out);
  } catch (const ComponentError& e) {
    bad(path + ": " + e.message());
  }
  return out;
}

void validate_mesh(const ObjectMesh& m) {
  const Eigen::Index nv = m.vertices.rows();
  if (nv == 0) bad("no vertices");
  if (m.faces.rows() == 0) bad("no faces");
  for (Eigen::Index v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(m.vertices(v, k)))
        bad("vertex " + std::to_string(v) + " has a " +
            (std::isnan(m.vertices(v, k)) ? "NaN" : "infinite") + " coordinate");
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.faces(f, k) < 0 || m.faces(f, k) >= nv)
        bad("face " + std::to_string(f) + " refers to vertex " + std::to_string(m.faces(f, k)) +
            ", outside [0, " + std::to_string(nv) + ")");
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    if (degenerate(m, f))
      bad("face " + std::to_string(f) + " is degenerate (repeated vertex or zero area); " +
          "import with --drop-degenerate to remove such faces");
  if (m.colors.rows() != 0 && m.colors.rows() != nv)
    bad(std::to_string(m.colors.rows()) + " colours for " + std::to_string(nv) + " vertices");
}

std::size_t drop_degenerate_faces(ObjectMesh& m) {
  const Eigen::Index nv = m.vertices.rows();
  Eigen::Index kept = 0;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    bool in_range = true;
    for (int k = 0; k < 3; ++k) in_range &= m.faces(f, k) >= 0 && m.faces(f, k) < nv;
    if (in_range && degenerate(m, f)) continue;  // out-of-range faces stay to be reported
    m.faces.row(kept++) = m.faces.row(f);
  }
  const std::size_t dropped = static_cast<std::size_t>(m.faces.rows() - kept);
  m.faces.conservativeResize(kept, 3);
  return dropped;
}

}  // namespace freehoi
