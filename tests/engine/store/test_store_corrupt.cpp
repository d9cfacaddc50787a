// Truncated, byte-flipped and foreign files give clear errors, never crashes (this file runs
// under ASan/UBSan in CI, which turns any out-of-bounds access into a failure).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/entity_json.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

std::string read_all(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Opens and reads everything; returns "" on success or the error text.
std::string open_and_verify(const std::string& store) {
  try {
    StoreReader r(store, test::test_catalog());
    r.verify();
    (void)r.load_index();
    (void)r.info();
    return "";
  } catch (const h5::StoreError& e) {
    return e.what();
  }
}

class CorruptStore : public ::testing::Test {
 protected:
  void SetUp() override {
    StoreWriter w(dir_ / "s", test::test_catalog(), OpenMode::kCreate);
    for (int i = 0; i < 20; ++i) {
      EntityRecord e(entity_id_from_key("e" + std::to_string(i)));
      test::fill_test_entity(e, static_cast<std::uint64_t>(i) * 7 + 1);
      w.add(e);
    }
    w.close();
    shard_ = dir_ / "s/shard-000000.h5";
    original_ = read_all(shard_);
    ASSERT_EQ(open_and_verify(dir_ / "s"), "");
  }
  void write(const std::string& bytes) { std::ofstream(shard_, std::ios::binary) << bytes; }

  test::TempDir dir_;
  std::string shard_, original_;
};

TEST_F(CorruptStore, TruncatedFilesAreErrors) {
  for (std::size_t size : {std::size_t{0}, std::size_t{7}, std::size_t{100}, std::size_t{2048},
                           original_.size() / 2, original_.size() - 100, original_.size() - 1}) {
    write(original_.substr(0, size));
    const std::string err = open_and_verify(dir_ / "s");
    EXPECT_NE(err, "") << "truncated to " << size << " bytes and still opened";
    EXPECT_NE(err.find("shard-000000.h5"), std::string::npos) << err;
  }
}

// Everything a reader can see of the store: every entity's components and the index.
std::string contents(const std::string& store) {
  StoreReader r(store, test::test_catalog());
  nlohmann::json j = nlohmann::json::array();
  EntityRecord e;
  for (EntityId id : r.ids()) {
    r.read(id, e);
    j.push_back(entity_to_json(e, test::test_catalog()));
  }
  const IndexTable t = r.load_index();
  for (std::size_t i = 0; i < t.size(); ++i) {
    nlohmann::json row = {t.entity_id[i], t.presence[i], t.status[i]};
    for (const auto& c : t.columns) row.push_back(c.text(i));
    j.push_back(row);
  }
  return j.dump();
}

TEST_F(CorruptStore, FlippedBytesAreErrorsOrChangeNothing) {
  const std::string want = contents(dir_ / "s");
  int detected = 0, harmless = 0, tried = 0;
  std::vector<std::size_t> silent;
  // Flip one byte at 197 positions spread over the file (metadata, index and component chunks).
  for (int k = 0; k < 197; ++k) {
    std::string bytes = original_;
    const std::size_t pos = (bytes.size() - 1) * static_cast<std::size_t>(k) / 196;
    bytes[pos] = static_cast<char>(bytes[pos] ^ 0x5a);
    write(bytes);
    ++tried;
    if (open_and_verify(dir_ / "s") != "") {
      ++detected;
      continue;
    }
    std::string got;
    try {
      got = contents(dir_ / "s");
    } catch (const std::exception&) {
      ++detected;
      continue;
    }
    if (got == want)
      ++harmless;
    else
      silent.push_back(pos);
  }
  std::printf(
      "flipped bytes: %d detected, %d changed nothing, %zu changed values unnoticed (of %d)\n",
      detected, harmless, silent.size(), tried);
  // Chunks carry Fletcher-32 and zlib's Adler-32, object headers HDF5's checksums, and a wrong
  // chunk-index entry leads to a chunk whose checksum fails. What goes unnoticed is what HDF5
  // never reads (free space, unused chunk-index slots, padding), which changes nothing, and the
  // small variable-length name tables of the index (the global heap has no checksum).
  // Most of a small shard is room HDF5 never reads (its chunk-index nodes have room for 64
  // chunks), so most flips change nothing; those in the data are found.
  EXPECT_GE(detected, tried / 6);
  EXPECT_LE(silent.size(), 2u) << "first at byte " << (silent.empty() ? 0 : silent[0]);
}

// A chunk whose checksum fails is reported with the shard, the entity, the component and the
// field it belongs to (`info --verify` printed only "read rows (... Fletcher32 ...)").
TEST_F(CorruptStore, AFailingChunkIsNamedByShardComponentAndField) {
  haddr_t address = 0;
  hsize_t chunk_size = 0;
  {
    h5::Handle file(H5Fopen(shard_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    ASSERT_GE(file, 0);
    h5::Handle values(H5Dopen2(file, "components/Cloud/points/values", H5P_DEFAULT));
    ASSERT_GE(values, 0);
    h5::Handle space(H5Dget_space(values));
    unsigned filters = 0;
    hsize_t offset[2];
    ASSERT_GE(H5Dget_chunk_info(values, space, 0, offset, &filters, &address, &chunk_size), 0);
  }
  ASSERT_GT(chunk_size, 16u);
  std::string bytes = original_;
  for (hsize_t k = 4; k < 12; ++k)
    bytes[address + k] = static_cast<char>(bytes[address + k] ^ 0xff);
  write(bytes);
  const std::string err = open_and_verify(dir_ / "s");
  ASSERT_NE(err, "") << "a corrupt chunk went unnoticed";
  for (const char* part :
       {"shard-000000.h5", ": entity ", "component Cloud", "field points", "corrupt"})
    EXPECT_NE(err.find(part), std::string::npos) << part << " not in: " << err;
}

TEST_F(CorruptStore, ForeignFilesAreErrors) {
  write("this is a text file, not HDF5\n");
  EXPECT_NE(open_and_verify(dir_ / "s").find("not an HDF5 file"), std::string::npos);
  {
    fs::remove(shard_);
    h5::Handle f(H5Fcreate(shard_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    h5::write_attr_string(f, "title", "somebody else's data");
  }
  EXPECT_NE(open_and_verify(dir_ / "s").find("not a freehoi store shard"), std::string::npos);
  EXPECT_NE(open_and_verify(dir_ / "nonexistent").find("no such store"), std::string::npos);
}

}  // namespace
}  // namespace freehoi
