// The cloud a TOUCH model was trained on (systems/touch/model_points.hpp): kept when its count
// is the model's, drawn anew from the mesh when not, and a clear failure without a mesh.
#include <gtest/gtest.h>

#include "engine/registry.hpp"
#include "engine/scheduler.hpp"
#include "product_util.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/touch/model_points.hpp"

namespace freehoi {
namespace {

TEST(ModelPoints, TheModelsCountIsKeptAnotherIsDrawnFromTheMesh) {
  const ObjectMesh sphere = test::sphere_mesh(0.04, 2);
  const ObjectPoints imported = sample_surface_points(sphere, 300, 7);
  // The model's count: the same cloud, untouched.
  const ObjectPoints same = points_for_model(&imported, &sphere, 300, 99);
  EXPECT_TRUE(same.points == imported.points);
  EXPECT_TRUE(same.normals == imported.normals);
  // Another: 128 points on the same 4 cm sphere, normalized to the unit ball, unit normals,
  // s_O the radius; the points of sample_surface_points for the seed given.
  const ObjectPoints drawn = points_for_model(&imported, &sphere, 128, 99);
  ASSERT_EQ(drawn.points.rows(), 128);
  ASSERT_EQ(drawn.normals.rows(), 128);
  EXPECT_TRUE(drawn.points == sample_surface_points(sphere, 128, 99).points);
  EXPECT_NEAR(drawn.scale_m, 0.04, 2e-3);
  const PointsXd metres = drawn.points_m();
  for (Eigen::Index i = 0; i < metres.rows(); ++i) {
    EXPECT_LE(drawn.points.row(i).norm(), 1.0f + 1e-5f);
    EXPECT_NEAR(drawn.normals.row(i).norm(), 1.0f, 1e-4f);
    EXPECT_NEAR(metres.row(i).norm(), 0.04, 1.5e-3);  // on the faceted sphere
  }
  // Absent points: drawn too.
  EXPECT_EQ(points_for_model(nullptr, &sphere, 64, 1).points.rows(), 64);
}

TEST(ModelPoints, AnotherCountWithoutAMeshFailsNamingBoth) {
  const ObjectPoints imported = sample_surface_points(test::sphere_mesh(0.04, 1), 300, 7);
  try {
    points_for_model(&imported, nullptr, 1024, 0);
    FAIL() << "no mesh, and the count was accepted";
  } catch (const ComponentError& e) {
    EXPECT_EQ(e.component(), "ObjectPoints");
    const std::string m = e.what();
    EXPECT_NE(m.find("has 300 points"), std::string::npos) << m;
    EXPECT_NE(m.find("trained on 1024"), std::string::npos) << m;
    EXPECT_NE(m.find("no ObjectMesh"), std::string::npos) << m;
  }
}

// The system: per entity, seeded by (seed, id), so each object its own draw whatever the order.
TEST(ModelPoints, TheSystemDrawsEachEntityFromItsOwnSeed) {
  const ObjectMesh sphere = test::sphere_mesh(0.04, 2);
  Registry reg;
  for (EntityId id : {EntityId{11}, EntityId{12}}) {
    reg.create(id);
    reg.emplace<ObjectMesh>(id, sphere);
    reg.emplace<ObjectPoints>(id, sample_surface_points(sphere, 300, id));
  }
  Scheduler graph;
  graph.add(make_model_points_system(128, 5));
  graph.run_batch(reg);
  const ObjectPoints& a = reg.get<ObjectPoints>(EntityId{11});
  const ObjectPoints& b = reg.get<ObjectPoints>(EntityId{12});
  EXPECT_EQ(a.points.rows(), 128);
  EXPECT_EQ(b.points.rows(), 128);
  EXPECT_FALSE(a.points == b.points);
  EXPECT_TRUE(a.points ==
              points_for_model(nullptr, &sphere, 128, 5 ^ (11 * 0x9e3779b97f4a7c15ull)).points);
}

}  // namespace
}  // namespace freehoi
