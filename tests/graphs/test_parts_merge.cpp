// Scale-out: --part I/N partitions and `freehoi merge`, checked against one run of the whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "components/catalog.hpp"
#include "engine/part.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/data/data_dir.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

TEST(Parts, ParsedStrictlyAndBalanced) {
  const Part p = parse_part("1/4");
  EXPECT_EQ(p.index, 1);
  EXPECT_EQ(p.count, 4);
  for (const char* bad : {"4/4", "-1/3", "a/b", "1", "0/0", "1/4x", ""})
    EXPECT_THROW(parse_part(bad), std::invalid_argument) << bad;
  // Every entity in exactly one part, the parts about equal.
  int counts[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4000; ++k) {
    const EntityId id = entity_id_from_key("clips/" + std::to_string(k) + ".webm");
    int in = 0;
    for (int i = 0; i < 4; ++i)
      if (Part{i, 4}.contains(id)) ++counts[i], ++in;
    ASSERT_EQ(in, 1) << k;
  }
  for (int c : counts) EXPECT_NEAR(c, 1000, 100);
}

std::size_t entities_of(const std::string& store) {
  return StoreReader(store, component_catalog()).entities();
}

TEST(Parts, PartsMergedEqualOneRun) {
  test::TempDir dir;
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  const std::string meshes = data_path("open/meshes");
  auto import = [&](const std::string& out, const std::string& part) {
    std::vector<std::string> args = {
        test::freehoi_bin(), "import-meshes", meshes, "--out", out, "--threads", "2",
        "--no-progress"};
    if (!part.empty()) args.insert(args.end(), {"--part", part});
    return test::run_and_wait(args);
  };
  ASSERT_EQ(import(dir / "whole", ""), 0);
  std::vector<std::string> parts;
  std::set<EntityId> seen;
  std::size_t sum = 0;
  for (int i = 0; i < 3; ++i) {
    parts.push_back(dir / ("part" + std::to_string(i)));
    ASSERT_EQ(import(parts.back(), std::to_string(i) + "/3"), 0);
    for (EntityId id : StoreReader(parts.back(), component_catalog()).ids())
      EXPECT_TRUE(seen.insert(id).second) << "entity " << id << " in two parts";
    sum += entities_of(parts.back());
  }
  EXPECT_EQ(sum, entities_of(dir / "whole"));
  EXPECT_GE(entities_of(dir / "whole"), 5u);

  std::vector<std::string> merge = {test::freehoi_bin(), "merge"};
  merge.insert(merge.end(), parts.begin(), parts.end());
  merge.insert(merge.end(), {"--out", dir / "merged"});
  ASSERT_EQ(test::run_and_wait(merge), 0);
  unsetenv("SOURCE_DATE_EPOCH");
  // Same entities, same component bytes, read with h5py alone.
  std::string out;
  EXPECT_EQ(test::run_python("compare_entities.py", (dir / "merged") + " " + (dir / "whole"), &out),
            0)
      << out;
  EXPECT_EQ(StoreReader(dir / "merged", component_catalog()).shards(), 3u);
  // info and query over the parts at once.
  ASSERT_EQ(test::run_command(
                test::freehoi_bin() + " info " + parts[0] + " " + parts[1] + " " + parts[2], &out),
            0);
  EXPECT_NE(out.find("total      3 stores: " + std::to_string(sum) + " entities"),
            std::string::npos)
      << out;
  ASSERT_EQ(test::run_command(test::freehoi_bin() + " query " + parts[0] + " " + parts[1] + " " +
                                  parts[2] + " --where 'has:SourceFile'",
                              &out),
            0);
  EXPECT_EQ(static_cast<std::size_t>(std::count(out.begin(), out.end(), '\n')), sum) << out;

  // Refusals leave nothing behind: an id in two inputs, an output that holds a store, a
  // corrupt input.
  ASSERT_EQ(test::run_command(test::freehoi_bin() + " merge " + parts[0] + " " + parts[0] +
                                  " --out " + (dir / "twice") + " 2>&1",
                              &out),
            1);
  EXPECT_NE(out.find("in more than one input store"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "twice"));
  EXPECT_NE(test::run_command(test::freehoi_bin() + " merge " + parts[0] + " --out " +
                              (dir / "whole") + " 2>&1"),
            0);
  EXPECT_EQ(entities_of(dir / "whole"), sum);
  std::filesystem::copy(parts[1], dir / "bad");
  const std::string shard = StoreReader(dir / "bad", component_catalog()).shard_paths().at(0);
  {
    std::fstream f(shard, std::ios::in | std::ios::out | std::ios::binary);
    const auto size = std::filesystem::file_size(shard);
    for (std::uint64_t at = size / 3; at < size * 2 / 3; at += 512) {
      f.seekp(static_cast<std::streamoff>(at));
      f.put('\x5a');
    }
  }
  EXPECT_NE(test::run_command(test::freehoi_bin() + " merge " + parts[0] + " " + (dir / "bad") +
                              " --out " + (dir / "m_bad") + " 2>&1"),
            0);
  EXPECT_FALSE(std::filesystem::exists(dir / "m_bad"));
}

}  // namespace
}  // namespace freehoi
