#include "engine/store/review_shards.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/store/hdf5.hpp"
#include "engine/store/shard_file.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "freehoi-review-shard";
constexpr int kVersion = 2;  // 2: the note table fixed-length strings; 1 still read
constexpr const char* kDir = "reviews";
constexpr const char* kPrefix = "review-";
constexpr const char* kSuffix = ".h5";

[[noreturn]] void os_fail(const std::string& what, int err) {
  throw h5::StoreError(what + ": " + std::strerror(err), err);
}

// The number of a review shard's file name, or -1.
int shard_number(const std::string& name) {
  const std::size_t prefix = std::strlen(kPrefix), suffix = std::strlen(kSuffix);
  if (name.size() != prefix + 6 + suffix || !name.starts_with(kPrefix) || !name.ends_with(kSuffix))
    return -1;
  const std::string digits = name.substr(prefix, 6);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stoi(digits);
}

template <class T>
void write_column(hid_t file, const char* name, hid_t type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  h5::Handle space(h5::check(H5Screate_simple(1, &n, nullptr), name));
  std::string what = "create ";
  what += name;
  h5::Handle d(
      h5::check(H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), what));
  if (n) h5::check_status(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
}

template <class T>
std::vector<T> read_column(hid_t file, const char* name, hid_t type, std::size_t rows,
                           const std::string& path) {
  const std::string what = path + ": " + name;
  if (!h5::exists(file, name)) throw h5::StoreError(what + " is missing");
  h5::Handle d(h5::check(H5Dopen2(file, name, H5P_DEFAULT), what));
  const h5::DatasetShape shape = h5::dataset_shape(d);
  if (shape.rows != rows || !shape.inner.empty())
    throw h5::StoreError(what + " has " + std::to_string(shape.rows) + " rows, entity_id " +
                         std::to_string(rows));
  std::vector<T> out(rows);
  if (rows) h5::check_status(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), what);
  return out;
}

}  // namespace

const char* review_verdict_name(ReviewVerdict v) {
  switch (v) {
    case ReviewVerdict::kAccepted:
      return "accepted";
    case ReviewVerdict::kRejected:
      return "rejected";
    default:
      return "none";
  }
}

ReviewVerdict parse_review_verdict(const std::string& name) {
  if (name == "none") return ReviewVerdict::kNone;
  if (name == "accepted") return ReviewVerdict::kAccepted;
  if (name == "rejected") return ReviewVerdict::kRejected;
  throw std::invalid_argument("review verdict '" + name + "' is not none, accepted or rejected");
}

std::vector<std::string> review_shard_paths(const std::string& store_dir) {
  std::vector<std::pair<int, std::string>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(store_dir) / kDir, ec)) {
    const int n = shard_number(e.path().filename().string());
    if (n >= 0 && e.is_regular_file()) found.emplace_back(n, e.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::string append_review_shard(const std::string& store_dir,
                                const std::vector<ReviewDecision>& decisions) {
  h5::quiet();
  const fs::path dir = fs::path(store_dir) / kDir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) os_fail("create " + dir.string(), ec.value());
  const std::string tmp = (dir / (kPrefix + std::to_string(::getpid()) + ".tmp")).string();
  {
    h5::Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!file.valid()) {
      const int err = errno;
      throw h5::StoreError("create " + tmp + ": " + h5::last_error(), err);
    }
    h5::write_attr_string(file, "freehoi_format", kFormat);
    h5::write_attr_i64(file, "format_version", kVersion);
    std::vector<std::uint64_t> ids;
    std::vector<std::uint8_t> verdicts;
    std::vector<std::int64_t> times;
    std::vector<std::string> notes;
    for (const auto& d : decisions) {
      ids.push_back(d.id);
      verdicts.push_back(static_cast<std::uint8_t>(d.verdict));
      times.push_back(d.time_unix_s);
      notes.push_back(d.note);
    }
    write_column(file, "entity_id", H5T_NATIVE_UINT64, ids);
    write_column(file, "verdict", H5T_NATIVE_UINT8, verdicts);
    {
      h5::Handle v(h5::check(H5Dopen2(file, "verdict", H5P_DEFAULT), "verdict"));
      h5::write_attr_strings(v, "values", {"none", "accepted", "rejected"});
    }
    write_column(file, "time_unix_s", H5T_NATIVE_INT64, times);
    h5::write_string_table(file, "note", notes);
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      throw h5::StoreError("write " + tmp + ": " + h5::last_error(), err);
    }
  }
  try {
    fsync_path(tmp, false);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  // link() never replaces an existing file: another writer that took the same number makes
  // this one take the next.
  const auto existing = review_shard_paths(store_dir);
  int next = existing.empty() ? 0 : shard_number(fs::path(existing.back()).filename()) + 1;
  for (;; ++next) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%06d%s", kPrefix, next, kSuffix);
    const std::string path = (dir / name).string();
    if (::link(tmp.c_str(), path.c_str()) == 0) {
      ::unlink(tmp.c_str());
      fsync_path(dir.string(), true);
      return path;
    }
    if (errno != EEXIST) {
      const int err = errno;
      ::unlink(tmp.c_str());
      os_fail("link " + tmp + " -> " + path, err);
    }
  }
}

std::unordered_map<EntityId, ReviewDecision> read_reviews(const std::string& store_dir) {
  h5::quiet();
  std::unordered_map<EntityId, ReviewDecision> out;
  for (const auto& path : review_shard_paths(store_dir)) {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!file.valid()) throw h5::StoreError(path + ": not an HDF5 file (" + h5::last_error() + ")");
    if (!h5::has_attr(file, "freehoi_format") ||
        h5::read_attr_string(file, "freehoi_format") != kFormat)
      throw h5::StoreError(path + ": not a freehoi review shard");
    if (const auto v = h5::read_attr_i64(file, "format_version"); v < 1 || v > kVersion)
      throw h5::StoreError(path + ": review shard format version " +
                           std::to_string(h5::read_attr_i64(file, "format_version")) +
                           ", this freehoi reads " + std::to_string(kVersion));
    if (!h5::exists(file, "entity_id")) throw h5::StoreError(path + ": entity_id is missing");
    h5::Handle ids_d(h5::check(H5Dopen2(file, "entity_id", H5P_DEFAULT), path));
    const std::size_t rows = h5::dataset_shape(ids_d).rows;
    const auto ids = read_column<std::uint64_t>(file, "entity_id", H5T_NATIVE_UINT64, rows, path);
    const auto verdicts = read_column<std::uint8_t>(file, "verdict", H5T_NATIVE_UINT8, rows, path);
    const auto times = read_column<std::int64_t>(file, "time_unix_s", H5T_NATIVE_INT64, rows, path);
    const auto notes = h5::read_string_table(file, "note");
    if (notes.size() != rows) throw h5::StoreError(path + ": note and entity_id differ in rows");
    for (std::size_t i = 0; i < rows; ++i) {
      if (verdicts[i] > 2)
        throw h5::StoreError(path + ": row " + std::to_string(i) + " has verdict " +
                             std::to_string(verdicts[i]) + " (0 none, 1 accepted, 2 rejected)");
      out[ids[i]] =
          ReviewDecision{ids[i], static_cast<ReviewVerdict>(verdicts[i]), notes[i], times[i]};
    }
  }
  return out;
}

}  // namespace freehoi
