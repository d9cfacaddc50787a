#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/import_meshes.hpp"
#include "systems/mesh/export_mesh.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;
const std::string kMeshDir = test::source_dir() + "/data/open/meshes/";

std::size_t count_lines(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += line.rfind(prefix, 0) == 0;
  return n;
}

std::size_t ply_count(const std::string& path, const std::string& element) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  const std::regex re("element " + element + " ([0-9]+).*");
  std::smatch m;
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0)
    if (std::regex_match(line, m, re)) return std::stoul(m[1]);
  return 0;
}

TEST(MeshImport, ObjBunnyMatchesTheFile) {
  const std::string path = kMeshDir + "bunny.obj";
  ASSERT_TRUE(fs::exists(path)) << "run scripts/fetch-data";
  const ObjectMesh m = load_mesh_file(path, {});
  validate_mesh(m);
  EXPECT_EQ(static_cast<std::size_t>(m.faces.rows()), count_lines(path, "f "));
  EXPECT_EQ(static_cast<std::size_t>(m.vertices.rows()), count_lines(path, "v "));
}

TEST(MeshImport, PlyMatchesItsHeader) {
  for (const char* name : {"bunny_viz.ply", "wuson.ply"}) {
    const std::string path = kMeshDir + name;
    const ObjectMesh m = load_mesh_file(path, {});
    validate_mesh(m);
    EXPECT_EQ(static_cast<std::size_t>(m.faces.rows()), ply_count(path, "face")) << name;
    EXPECT_LE(static_cast<std::size_t>(m.vertices.rows()), ply_count(path, "vertex")) << name;
  }
}

// Files the fuzzer found (tests/fuzz/regressions/mesh_import; their first byte picks the
// extension): assimp 5.2.5 loops forever on the first and aborts on the second; freehoi refuses
// both with an error that says why.
TEST(MeshImport, MalformedPlyIsAClearErrorNotAHangOrAbort) {
  test::TempDir dir;
  const std::string regressions = test::source_dir() + "/tests/fuzz/regressions/mesh_import/";
  const std::pair<const char*, const char*> cases[] = {
      {"ply-no-end-header-hang", "without end_header"},
      {"ply-truncated-faces-assert", "has no vertices"}};
  for (const auto& [name, why] : cases) {
    std::ifstream in(regressions + name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    ASSERT_GT(bytes.size(), 1u) << name;
    const std::string path = dir / (std::string(name) + ".ply");
    std::ofstream(path, std::ios::binary) << bytes.substr(1);
    try {
      load_mesh_file(path, {});
      ADD_FAILURE() << name << " loaded";
    } catch (const ComponentError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(MeshImport, GlbBoxIsTheUnitCube) {
  const ObjectMesh m = load_mesh_file(kMeshDir + "box.glb", {});
  validate_mesh(m);
  EXPECT_EQ(m.faces.rows(), 12);
  EXPECT_EQ(m.vertices.rows(), 24);  // 4 per side: the UV seams keep corners apart
  EXPECT_NEAR(m.vertices.cwiseAbs().maxCoeff(), 0.5f, 1e-6f);
  EXPECT_NEAR(m.vertices.cwiseAbs().minCoeff(), 0.5f, 1e-6f);
}

TEST(MeshImport, StlFaceCountMatchesBinaryHeader) {
  const std::string path = kMeshDir + "spider.stl";
  std::ifstream in(path, std::ios::binary);
  in.seekg(80);
  std::uint32_t header_faces = 0;
  in.read(reinterpret_cast<char*>(&header_faces), 4);
  std::size_t dropped = 0;
  MeshLoadSettings s;
  s.drop_degenerate_faces = true;
  const ObjectMesh m = load_mesh_file(path, s, &dropped);
  validate_mesh(m);
  EXPECT_GT(dropped, 0u);  // this real model has zero-area faces
  EXPECT_EQ(static_cast<std::size_t>(m.faces.rows()) + dropped, header_faces);
  // Without --drop-degenerate the same file is a clear failure.
  MeshLoadSettings as_read;
  as_read.validate = false;
  const ObjectMesh raw = load_mesh_file(path, as_read);
  EXPECT_THROW(load_mesh_file(path, {}), ComponentError);
  try {
    validate_mesh(raw);
    FAIL();
  } catch (const ComponentError& e) {
    EXPECT_EQ(e.component(), "ObjectMesh");
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos);
  }
}

TEST(MeshImport, FbxAnd3dsLoad) {
  MeshLoadSettings s;
  s.drop_degenerate_faces = true;
  for (const char* name : {"spider.fbx", "cat.3ds", "horse.3ds"}) {
    const ObjectMesh m = load_mesh_file(kMeshDir + name, s);
    EXPECT_NO_THROW(validate_mesh(m)) << name;
    EXPECT_GT(m.faces.rows(), 100) << name;
  }
}

TEST(MeshImport, BadMeshesGiveClearErrors) {
  test::TempDir dir;
  struct Case {
    const char* file;
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "infinite"},
      {"degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 4\nf 1 2 3\n",
       "face 1 is degenerate"},
      {"repeated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\n", "degenerate"},
      {"empty.obj", "", "ObjectMesh"},
      {"points.obj", "v 0 0 0\nv 1 0 0\n", "ObjectMesh"},
      {"garbage.ply", "ply\nformat nonsense\n", "ObjectMesh"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "ObjectMesh"},
  };
  for (const Case& c : cases) {
    const std::string path = dir / c.file;
    std::ofstream(path) << c.text;
    try {
      validate_mesh(load_mesh_file(path, {}));
      ADD_FAILURE() << c.file << " was accepted";
    } catch (const ComponentError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos)
          << c.file << ": " << e.what();
    }
  }
  // Index range and emptiness are validate_mesh's own checks too (assimp may catch them first).
  ObjectMesh m;
  m.vertices.setZero(3, 3);
  m.vertices(1, 0) = 1;
  m.vertices(2, 1) = 1;
  m.faces.resize(1, 3);
  m.faces << 0, 1, 3;
  EXPECT_THROW(validate_mesh(m), ComponentError);
  m.faces << 0, 1, 2;
  EXPECT_NO_THROW(validate_mesh(m));
  m.vertices(2, 2) = std::nanf("");
  try {
    validate_mesh(m);
    ADD_FAILURE() << "NaN vertex accepted";
  } catch (const ComponentError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 2 has a NaN coordinate"), std::string::npos);
  }
  m.vertices(2, 2) = 0;
  m.colors.setZero(2, 3);
  EXPECT_THROW(validate_mesh(m), ComponentError);
}

TEST(MeshImport, RunGoesOnPastBadFilesAndExportRoundTrips) {
  test::TempDir dir;
  fs::create_directories(dir / "in");
  fs::copy_file(kMeshDir + "box.glb", dir / "in/box.glb");
  fs::copy_file(kMeshDir + "bunny_viz.ply", dir / "in/bunny.ply");
  std::ofstream(dir / "in/inf.obj") << "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n";
  std::ofstream(dir / "in/empty.stl") << "";
  ImportMeshesOptions o;
  o.input_dir = dir / "in";
  o.store_dir = dir / "store";
  o.run.progress = false;
  const auto res = import_meshes(o);
  EXPECT_EQ(res.found, 4u);
  EXPECT_EQ(res.written, 4u);
  EXPECT_EQ(res.failed, 2u);
  StoreReader r(dir / "store", component_catalog());
  EntityRecord e;
  r.read(entity_id_from_key("inf.obj"), e);
  ASSERT_NE(e.find<Failure>(), nullptr);
  EXPECT_EQ(e.find<Failure>()->system, "import_mesh");
  EXPECT_EQ(e.find<Failure>()->component, "ObjectMesh");
  EXPECT_NE(failure_line(e.id(), e.find<SourceFile>()->key, *e.find<Failure>())
                .find("(inf.obj): import_mesh: ObjectMesh: "),
            std::string::npos);
  EXPECT_EQ(e.find<ObjectMesh>(), nullptr);
  r.read(entity_id_from_key("box.glb"), e);
  ASSERT_NE(e.find<ObjectMesh>(), nullptr);
  ASSERT_NE(e.find<ObjectPoints>(), nullptr);
  // Export in every format and read it back.
  for (const char* fmt : {"obj", "ply", "glb"}) {
    const std::string out = dir / (std::string("box.") + fmt);
    export_mesh_file(*e.find<ObjectMesh>(), out, fmt);
    const ObjectMesh back = load_mesh_file(out, {});
    EXPECT_EQ(back.faces.rows(), 12) << fmt;
    EXPECT_NEAR(back.vertices.cwiseAbs().maxCoeff(), 0.5f, 1e-5f) << fmt;
  }
}

}  // namespace
}  // namespace freehoi
