// synth-objects as a user runs it: the same store on 1 and 2 threads (compare_stores.py, h5py),
// the categories in turn with the category as the object noun, s_O of each object its points'
// largest radius in metres, --resume adding only what is missing, an unknown category named.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "components/captions.hpp"
#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "engine/source_file.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/synth_hoi.hpp"
#include "graphs/synth_objects.hpp"
#include "product_util.hpp"
#include "systems/synth/everyday_objects.hpp"

namespace freehoi {
namespace {

SynthObjectsOptions options(const std::string& store, int threads) {
  SynthObjectsOptions o;
  o.store_dir = store;
  o.count = 20;
  o.categories = {"mug", "banana", "phone", "knife"};
  o.seed = 3;
  o.run.threads = threads;
  o.run.progress = false;
  o.run.write.shard_entities = 6;
  o.sample.num_points = 400;
  return o;
}

TEST(SynthObjects, TheSameStoreOnOneAndTwoThreadsWithTheCategoryAsTheNoun) {
  test::TempDir dir;
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  for (int threads : {1, 2}) {
    const SynthObjectsResult r =
        synth_objects(options(dir / ("s" + std::to_string(threads)), threads));
    EXPECT_EQ(r.written, 20u);
    EXPECT_EQ(r.failed, 0u);
  }
  unsetenv("SOURCE_DATE_EPOCH");
  std::string out;
  EXPECT_EQ(test::run_python("compare_stores.py", (dir / "s1") + " " + (dir / "s2"), &out), 0)
      << out;
  StoreReader r(dir / "s1", component_catalog());
  ASSERT_EQ(r.entities(), 20u);
  std::map<std::string, int> per_category;
  for (EntityId id : r.ids()) {
    EntityRecord e;
    r.read(id, e);
    const SourceFile& src = *e.find<SourceFile>();
    ++per_category[src.category];
    EXPECT_EQ(src.key.substr(0, src.key.find('/')), src.category);
    // The mesh is the generator's for this key and seed, and s_O is in metres: the largest
    // distance of the mesh's sampled points from their centroid, no more than the mesh's
    // largest distance from that centroid.
    const ObjectMesh& mesh = *e.find<ObjectMesh>();
    const ObjectMesh again = make_everyday_object(src.category, everyday_instance_seed(3, src.key));
    EXPECT_TRUE(mesh.vertices == again.vertices) << src.key;
    const ObjectPoints& pts = *e.find<ObjectPoints>();
    EXPECT_EQ(pts.points.rows(), 400);
    const Eigen::RowVector3f lo = mesh.vertices.colwise().minCoeff();
    const Eigen::RowVector3f hi = mesh.vertices.colwise().maxCoeff();
    const float diagonal = (hi - lo).norm();
    EXPECT_GT(pts.scale_m, 0.25f * diagonal) << src.key;
    EXPECT_LT(pts.scale_m, diagonal) << src.key;
  }
  EXPECT_EQ(per_category,
            (std::map<std::string, int>{{"mug", 5}, {"banana", 5}, {"phone", 5}, {"knife", 5}}));
}

TEST(SynthObjects, ResumeMakesOnlyWhatIsMissing) {
  test::TempDir dir;
  SynthObjectsOptions o = options(dir / "s", 2);
  o.count = 8;
  EXPECT_EQ(synth_objects(o).written, 8u);
  o.count = 20;
  o.run.resume = true;
  const SynthObjectsResult r = synth_objects(o);
  EXPECT_EQ(r.skipped, 8u);
  EXPECT_EQ(r.written, 12u);
  EXPECT_EQ(StoreReader(dir / "s", component_catalog()).entities(), 20u);
}

TEST(SynthObjects, AnUnknownCategoryIsRefusedBeforeAnythingIsWritten) {
  test::TempDir dir;
  SynthObjectsOptions o = options(dir / "s", 1);
  o.categories = {"mug", "teapot"};
  try {
    synth_objects(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'teapot'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "s"));
}

// synth-hoi over a synth-objects store at the objects' own sizes (object_size_m 0): each sample's
// object is its source object, centred, at the size it was made, and its noun and caption name
// the category.
TEST(SynthObjects, SynthHoiKeepsTheirRealSizesAndNamesTheirCategories) {
  test::TempDir dir;
  SynthObjectsOptions objects = options(dir / "objects", 2);
  objects.count = 2;
  objects.categories = {"can", "phone"};
  objects.sample.num_points = 3000;
  ASSERT_EQ(synth_objects(objects).written, 2u);
  SynthHoiOptions o;
  o.objects_store = dir / "objects";
  o.out_store = dir / "hoi";
  o.hand = test::right_hand_file();
  o.samples = 6;
  o.object_size_m = 0;
  o.run.progress = false;
  o.run.threads = 2;
  synth_hoi(o);
  StoreReader source(dir / "objects", component_catalog());
  std::map<std::string, float> longest;  // category -> the made object's longest side, m
  for (EntityId id : source.ids()) {
    EntityRecord e;
    source.read(id, e);
    const ObjectMesh& m = *e.find<ObjectMesh>();
    longest[e.find<SourceFile>()->category] =
        (m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff()).maxCoeff();
  }
  StoreReader hoi(dir / "hoi", component_catalog());
  ASSERT_EQ(hoi.entities(), 6u);
  int captioned = 0;
  for (EntityId id : hoi.ids()) {
    EntityRecord e;
    hoi.read(id, e);
    const std::string noun = e.find<ClipMeta>()->object_noun;
    ASSERT_TRUE(longest.count(noun)) << noun;
    const ObjectMesh& m = *e.find<ObjectMesh>();
    const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff();
    const Eigen::RowVector3f hi = m.vertices.colwise().maxCoeff();
    EXPECT_NEAR((hi - lo).maxCoeff(), longest[noun], 1e-6) << noun;
    EXPECT_LT((lo + hi).cwiseAbs().maxCoeff(), 1e-6) << noun << ": not centred";
    if (const auto* c = e.find<Captions>()) {
      EXPECT_NE(c->ssc.find(noun), std::string::npos) << c->ssc;
      ++captioned;
    }
  }
  EXPECT_GE(captioned, 3);
}

}  // namespace
}  // namespace freehoi
