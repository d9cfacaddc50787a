#include "systems/mesh/export_mesh.hpp"

#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <memory>
#include <stdexcept>

namespace freehoi {

void export_mesh_file(const ObjectMesh& mesh, const std::string& path, const std::string& format) {
  const char* id = format == "obj"   ? "obj"
                   : format == "ply" ? "ply"
                   : format == "glb" ? "glb2"
                                     : nullptr;
  if (!id) throw std::invalid_argument("unknown export format '" + format + "' (obj, ply, glb)");
  // The aiScene destructor frees everything below it, so it is built with new[]/new.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{new aiMesh()};
  aiMesh* m = scene->mMeshes[0];
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.vertices.rows());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned v = 0; v < m->mNumVertices; ++v)
    m->mVertices[v] = aiVector3D(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
  if (mesh.colors.rows() == mesh.vertices.rows() && mesh.colors.rows() > 0) {
    m->mColors[0] = new aiColor4D[m->mNumVertices];
    for (unsigned v = 0; v < m->mNumVertices; ++v)
      m->mColors[0][v] = aiColor4D(mesh.colors(v, 0) / 255.f, mesh.colors(v, 1) / 255.f,
                                   mesh.colors(v, 2) / 255.f, 1.f);
  }
  m->mNumFaces = static_cast<unsigned>(mesh.faces.rows());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) m->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.faces(f, k));
  }
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), id, path) != AI_SUCCESS)
    throw std::runtime_error("export " + path + ": " + exporter.GetErrorString());
}

}  // namespace freehoi
