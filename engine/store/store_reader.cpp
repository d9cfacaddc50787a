#include "engine/store/store_reader.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <unordered_map>

#include "engine/store/chunk_reader.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/review_shards.hpp"
#include "engine/store/store_format.hpp"

namespace freehoi {

namespace fs = std::filesystem;
using h5::check;
using h5::Handle;
using h5::StoreError;

namespace {

// One field of one component in one shard, opened and validated on first use.
struct FieldReader {
  Handle values;
  h5::RowReader rows;                       // row reads of `values`
  std::vector<std::uint64_t> offsets;       // Ragged/String/StringList: rows + 1
  std::vector<std::uint64_t> item_offsets;  // StringList
  std::uint64_t value_rows = 0;
  // The file's (older) schema version has no such field: its rows read as the default.
  bool absent = false;
};

struct ComponentReader {
  bool opened = false;
  Handle group;
  std::vector<EntityId> ids;
  std::unordered_map<EntityId, std::uint32_t> row_of;
  std::vector<FieldReader> fields;
  std::vector<bool> field_open;
};

std::vector<std::uint64_t> read_u64(hid_t loc, const std::string& name, const std::string& what) {
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), what + ": missing dataset " + name));
  if (h5::dataset_dtype(d, what + "/" + name) != DType::kU64)
    throw StoreError(what + "/" + name + " is not uint64");
  const auto shape = h5::dataset_shape(d);
  if (!shape.inner.empty()) throw StoreError(what + "/" + name + " is not one-dimensional");
  std::vector<std::byte> bytes;
  h5::read_rows(d, DType::kU64, 0, shape.rows, bytes);
  std::vector<std::uint64_t> out(shape.rows);
  if (!bytes.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

// Appends index column `name` (rows values of `dtype`) to out, reading straight into it.
template <class T>
void append_column(hid_t loc, const char* name, DType dtype, std::uint64_t rows,
                   const std::string& what, std::vector<T>& out) {
  Handle d(check(H5Dopen2(loc, name, H5P_DEFAULT), what + ": missing index column " + name));
  if (h5::dataset_dtype(d, what) != dtype)
    throw StoreError(what + ": index column " + name + " has the wrong type");
  const auto shape = h5::dataset_shape(d);
  if (shape.rows != rows || !shape.inner.empty())
    throw StoreError(what + ": index column " + name + " has " + std::to_string(shape.rows) +
                     " rows, expected " + std::to_string(rows));
  const std::size_t at = out.size();
  out.resize(at + rows);
  read_dataset_parallel(d, dtype, rows, out.data() + at, what + ": index column " + name);
}

template <class T>
std::vector<T> read_column(hid_t loc, const char* name, DType dtype, std::uint64_t rows,
                           const std::string& what) {
  std::vector<T> out;
  append_column(loc, name, dtype, rows, what, out);
  return out;
}

Handle dataset_access() {
  Handle dapl(check(H5Pcreate(H5P_DATASET_ACCESS), "dataset access properties"));
  // Room for a few decompressed chunks per dataset, so neighbouring reads reuse them.
  h5::check_status(H5Pset_chunk_cache(dapl, 521, 4u << 20, 0.75), "chunk cache");
  return dapl;
}

void check_offsets(const std::vector<std::uint64_t>& o, std::uint64_t rows, std::uint64_t limit,
                   const std::string& what) {
  if (o.size() != rows + 1)
    throw StoreError(what + ": " + std::to_string(o.size()) + " offsets for " +
                     std::to_string(rows) + " rows");
  if (o.front() != 0) throw StoreError(what + ": offsets do not start at 0");
  for (std::size_t i = 1; i < o.size(); ++i)
    if (o[i] < o[i - 1]) throw StoreError(what + ": offsets decrease at row " + std::to_string(i));
  if (o.back() != limit)
    throw StoreError(what + ": offsets end at " + std::to_string(o.back()) + " but there are " +
                     std::to_string(limit) + " values");
}

}  // namespace

struct StoreReader::Shard {
  std::string path;
  int number = 0;
  // The shard's HDF5 file, opened on first use (the reader's constructor, to check it) and
  // again after close_datasets(), which closes it with its datasets: an open file keeps a
  // metadata cache (about 1 MiB) of its own.
  Handle file_handle;
  hid_t file() {
    if (!file_handle.valid())
      file_handle = Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                                 path + ": cannot open (truncated or corrupt?)"));
    return file_handle;
  }
  std::uint64_t rows = 0;
  // Entity ids in row order; loaded on first use (a query reads them into its own table).
  std::vector<EntityId> ids;
  bool ids_loaded = false;
  const std::vector<EntityId>& get_ids() {
    if (!ids_loaded) {
      Handle index(check(H5Gopen2(file(), "index", H5P_DEFAULT), path + ": open /index"));
      ids = read_column<std::uint64_t>(index, "entity_id", DType::kU64, rows, path);
      ids_loaded = true;
    }
    return ids;
  }
  // Shard's own bit order; loaded on first use (queries on other columns never need it).
  std::vector<std::uint64_t> presence;
  bool presence_loaded = false;
  const std::vector<std::uint64_t>& get_presence() {
    if (!presence_loaded) {
      Handle index(check(H5Gopen2(file(), "index", H5P_DEFAULT), path + ": open /index"));
      presence = read_column<std::uint64_t>(index, "presence", DType::kU64, rows, path);
      presence_loaded = true;
    }
    return presence;
  }
  std::vector<int> bit_to_catalog;  // shard bit -> catalog index, -1 if unknown
  std::vector<std::string> unknown_components;
  std::vector<ComponentReader> comps;  // by catalog index
  std::vector<int> versions;           // by catalog index: the file's schema version (0: none)
};

StoreReader::StoreReader(std::string dir, const ComponentCatalog& catalog)
    : dir_(std::move(dir)), catalog_(&catalog) {
  h5::quiet();
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) throw StoreError(dir_ + ": no such store directory");
  std::vector<std::pair<int, std::string>> files;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(store_format::kShardPrefix) ||
        !name.ends_with(store_format::kShardSuffix))
      continue;
    const std::string digits =
        name.substr(std::string(store_format::kShardPrefix).size(),
                    name.size() - std::string(store_format::kShardPrefix).size() -
                        std::string(store_format::kShardSuffix).size());
    if (digits.empty() ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    files.emplace_back(std::stoi(digits), entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty() && !fs::exists(fs::path(dir_) / store_format::kMarkerFile, ec) &&
      !fs::exists(fs::path(dir_) / store_format::kLockFile, ec))
    throw StoreError(dir_ + " is not a freehoi store (no shard files and no " +
                     store_format::kMarkerFile + ")");
  for (auto& [number, path] : files) {
    auto s = std::make_unique<Shard>();
    s->path = path;
    s->number = number;
    const std::string what = path;
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw StoreError(what + ": not an HDF5 file, or truncated or corrupt");
    if (!h5::has_attr(s->file(), "freehoi_format") ||
        h5::read_attr_string(s->file(), "freehoi_format") != store_format::kFormatName)
      throw StoreError(what + ": an HDF5 file but not a freehoi store shard");
    const auto version = h5::read_attr_i64(s->file(), "format_version");
    if (version < 1 || version > store_format::kFormatVersion)
      throw StoreError(what + ": store format version " + std::to_string(version) +
                       ", this freehoi reads up to " +
                       std::to_string(store_format::kFormatVersion));
    const auto rows = h5::read_attr_i64(s->file(), "entities");
    if (rows < 0) throw StoreError(what + ": negative entity count");
    s->rows = static_cast<std::uint64_t>(rows);
    if (!h5::exists(s->file(), "index")) throw StoreError(what + ": no /index group");
    Handle index(check(H5Gopen2(s->file(), "index", H5P_DEFAULT), what + ": open /index"));
    // The engine's index columns exist (read later, when needed; product columns are checked
    // when a query loads them).
    for (const char* column : {"entity_id", "presence", "status", "source_key"}) {
      if (H5Lexists(index, column, H5P_DEFAULT) <= 0)
        throw StoreError(what + ": missing index column " + column);
    }
    const auto names = h5::read_attr_strings(index, "component_names");
    if (names.size() > 64) throw StoreError(what + ": more than 64 component names");
    for (const std::string& n : names) {
      const int c = catalog.find(n);
      s->bit_to_catalog.push_back(c);
      if (c < 0) s->unknown_components.push_back(n);
    }
    s->comps.resize(catalog.size());
    s->versions.assign(catalog.size(), 0);
    // Check the schema version of every component group now: a newer file must be refused
    // before anything is misread.
    if (h5::exists(s->file(), "components")) {
      for (std::size_t c = 0; c < catalog.size(); ++c) {
        const ComponentSchema& schema = catalog.at(c).schema;
        const std::string gpath = "components/" + schema.name;
        if (!h5::exists(s->file(), gpath)) continue;
        Handle g(check(H5Gopen2(s->file(), gpath.c_str(), H5P_DEFAULT), what + ": open " + gpath));
        const auto v = h5::read_attr_i64(g, "schema_version");
        if (v < schema.oldest_version || v > schema.version)
          throw StoreError(what + ": component " + schema.name + " has schema version " +
                           std::to_string(v) + ", this freehoi reads versions " +
                           std::to_string(schema.oldest_version) + " to " +
                           std::to_string(schema.version));
        s->versions[c] = static_cast<int>(v);
      }
    }
    next_shard_ = std::max(next_shard_, number + 1);
    shards_.push_back(std::move(s));
  }
}

StoreReader::~StoreReader() = default;

std::size_t StoreReader::entities() const {
  std::size_t n = 0;
  for (auto& s : shards_) n += s->rows;
  return n;
}
std::size_t StoreReader::shards() const { return shards_.size(); }
int StoreReader::next_shard_number() const { return next_shard_; }

const std::unordered_map<EntityId, StoreReader::Location>& StoreReader::where() const {
  if (!where_) {
    where_ = std::make_unique<std::unordered_map<EntityId, Location>>();
    where_->reserve(entities());
    for (std::uint32_t s = 0; s < shards_.size(); ++s)
      for (std::uint32_t r = 0; r < shards_[s]->rows; ++r)
        where_->emplace(shards_[s]->get_ids()[r], Location{s, r});
  }
  return *where_;
}

std::vector<std::string> StoreReader::shard_paths() const {
  std::vector<std::string> out;
  for (const auto& s : shards_) out.push_back(s->path);
  return out;
}

bool StoreReader::contains(EntityId id) const { return where().count(id) != 0; }

std::vector<EntityId> StoreReader::ids() const {
  std::vector<EntityId> out;
  out.reserve(entities());
  for (auto& s : shards_) out.insert(out.end(), s->get_ids().begin(), s->get_ids().end());
  return out;
}

void StoreReader::for_each_index_row(
    const std::function<void(EntityId, const std::string&)>& fn) const {
  for (auto& s : shards_) {
    Handle g(check(H5Gopen2(s->file(), "index/source_key", H5P_DEFAULT),
                   s->path + ": missing /index/source_key"));
    Handle values(check(H5Dopen2(g, "values", H5P_DEFAULT), s->path + ": source_key/values"));
    const auto shape = h5::dataset_shape(values);
    std::vector<std::byte> bytes;
    h5::read_rows(values, DType::kU8, 0, shape.rows, bytes);
    const auto offsets = read_u64(g, "offsets", s->path + ": /index/source_key");
    check_offsets(offsets, s->rows, shape.rows, s->path + ": /index/source_key");
    for (std::size_t r = 0; r < s->rows; ++r)
      fn(s->get_ids()[r], std::string(reinterpret_cast<const char*>(bytes.data()) + offsets[r],
                                      offsets[r + 1] - offsets[r]));
  }
}

namespace {

void open_component(const std::string& shard_path, hid_t file, const ComponentSchema& schema,
                    ComponentReader& cr) {
  const std::string what = shard_path + ": component " + schema.name;
  const std::string gpath = "components/" + schema.name;
  cr.group = Handle(check(H5Gopen2(file, gpath.c_str(), H5P_DEFAULT), what + ": missing group"));
  cr.ids = read_u64(cr.group, "entity_id", what);
  for (std::uint32_t r = 0; r < cr.ids.size(); ++r) cr.row_of.emplace(cr.ids[r], r);
  cr.fields.resize(schema.fields.size());
  cr.field_open.assign(schema.fields.size(), false);
  cr.opened = true;
}

// One row of field f of a default-constructed component, as read_field would give it.
FieldData default_field(const ComponentInfo& info, std::size_t f) {
  const auto box = info.make_box();
  std::vector<FieldColumn> columns(info.schema.fields.size());
  info.pack(box->ptr, columns);
  const FieldColumn& c = columns[f];
  FieldData out;
  out.data = c.data;
  const FieldKind kind = info.schema.fields[f].kind;
  if (kind == FieldKind::kFixed) {
    out.rows = 1;
  } else if (kind == FieldKind::kStringList) {
    out.rows = c.offsets.back() - c.offsets.front();
    out.item_offsets = c.item_offsets;
  } else {
    out.rows = c.offsets.back() - c.offsets.front();
  }
  return out;
}

void open_field(const std::string& what, ComponentReader& cr, const FieldSchema& f,
                int file_version, int schema_version, FieldReader& fr) {
  const std::uint64_t rows = cr.ids.size();
  const std::string fwhat = what + "." + f.name;
  static Handle dapl = dataset_access();
  if (file_version < schema_version && H5Lexists(cr.group, f.name.c_str(), H5P_DEFAULT) <= 0) {
    fr.absent = true;  // added after the file's version
    return;
  }
  if (f.kind == FieldKind::kFixed) {
    fr.values = Handle(check(H5Dopen2(cr.group, f.name.c_str(), dapl), fwhat + ": missing"));
    if (h5::dataset_dtype(fr.values, fwhat) != f.dtype)
      throw StoreError(fwhat + ": dtype differs from the schema (" + dtype_name(f.dtype) + ")");
    const auto shape = h5::dataset_shape(fr.values);
    std::vector<std::uint64_t> want;
    for (auto d : f.shape) want.push_back(static_cast<std::uint64_t>(d));
    if (shape.rows != rows || shape.inner != want)
      throw StoreError(fwhat + ": shape differs from the schema");
    fr.rows = h5::RowReader(fr.values);
    return;
  }
  Handle g(check(H5Gopen2(cr.group, f.name.c_str(), H5P_DEFAULT), fwhat + ": missing group"));
  fr.values = Handle(check(H5Dopen2(g, "values", dapl), fwhat + ": missing values"));
  const DType want_dtype = f.kind == FieldKind::kRagged ? f.dtype : DType::kU8;
  if (h5::dataset_dtype(fr.values, fwhat) != want_dtype)
    throw StoreError(fwhat + ": values dtype differs from the schema");
  const auto shape = h5::dataset_shape(fr.values);
  std::vector<std::uint64_t> want_inner;
  if (f.kind == FieldKind::kRagged)
    for (std::size_t k = 1; k < f.shape.size(); ++k)
      want_inner.push_back(static_cast<std::uint64_t>(f.shape[k]));
  if (shape.inner != want_inner) throw StoreError(fwhat + ": values shape differs from schema");
  fr.value_rows = shape.rows;
  fr.offsets = read_u64(g, "offsets", fwhat);
  if (f.kind == FieldKind::kStringList) {
    fr.item_offsets = read_u64(g, "item_offsets", fwhat);
    check_offsets(fr.item_offsets, fr.item_offsets.empty() ? 0 : fr.item_offsets.size() - 1,
                  shape.rows, fwhat + "/item_offsets");
    check_offsets(fr.offsets, rows, fr.item_offsets.size() - 1, fwhat + "/offsets");
  } else {
    check_offsets(fr.offsets, rows, shape.rows, fwhat + "/offsets");
  }
  fr.rows = h5::RowReader(fr.values);
}

void read_field(const FieldSchema& f, FieldReader& fr, std::uint32_t row, FieldData& out) {
  out.item_offsets.clear();
  if (f.kind == FieldKind::kFixed) {
    fr.rows.read(f.dtype, row, row + 1, out.data);
    out.rows = 1;
    return;
  }
  const DType dtype = f.kind == FieldKind::kRagged ? f.dtype : DType::kU8;
  if (f.kind != FieldKind::kStringList) {
    fr.rows.read(dtype, fr.offsets[row], fr.offsets[row + 1], out.data);
    out.rows = fr.offsets[row + 1] - fr.offsets[row];
    return;
  }
  const std::uint64_t i0 = fr.offsets[row], i1 = fr.offsets[row + 1];
  const std::uint64_t b0 = fr.item_offsets[i0], b1 = fr.item_offsets[i1];
  fr.rows.read(DType::kU8, b0, b1, out.data);
  out.rows = i1 - i0;
  for (std::uint64_t i = i0; i <= i1; ++i) out.item_offsets.push_back(fr.item_offsets[i] - b0);
}

}  // namespace

void StoreReader::read(EntityId id, EntityRecord& out, const std::vector<std::string>* only) {
  const auto& where_map = where();
  auto it = where_map.find(id);
  if (it == where_map.end())
    throw StoreError("entity " + std::to_string(id) + " is not in " + dir_);
  Shard& s = *shards_[it->second.shard];
  const std::uint64_t bits = s.get_presence()[it->second.row];
  out.clear();
  out.set_id(id);
  std::vector<FieldData> data;
  for (std::size_t bit = 0; bit < s.bit_to_catalog.size(); ++bit) {
    if (!(bits >> bit & 1) || s.bit_to_catalog[bit] < 0) continue;
    const int c = s.bit_to_catalog[bit];
    const ComponentInfo& info = catalog_->at(static_cast<std::size_t>(c));
    if (only && std::find(only->begin(), only->end(), info.schema.name) == only->end()) continue;
    const std::string what =
        s.path + ": entity " + std::to_string(id) + ", component " + info.schema.name;
    ComponentReader& cr = s.comps[static_cast<std::size_t>(c)];
    if (!cr.opened) open_component(s.path, s.file(), info.schema, cr);
    auto row_it = cr.row_of.find(id);
    if (row_it == cr.row_of.end()) throw StoreError(what + ": marked present but has no row");
    data.resize(info.schema.fields.size());
    for (std::size_t f = 0; f < info.schema.fields.size(); ++f) {
      if (!cr.field_open[f]) {
        open_field(what, cr, info.schema.fields[f], s.versions[static_cast<std::size_t>(c)],
                   info.schema.version, cr.fields[f]);
        cr.field_open[f] = true;
      }
      if (cr.fields[f].absent) {
        data[f] = default_field(info, f);
        continue;
      }
      try {
        read_field(info.schema.fields[f], cr.fields[f], row_it->second, data[f]);
      } catch (const StoreError& e) {  // e.g. a chunk whose checksum fails: say where
        throw StoreError(what + ", field " + info.schema.fields[f].name + ": " + e.what() +
                         " (the shard is corrupt)");
      }
    }
    void* dst = out.emplace(info);
    try {
      info.unpack(data, dst);
    } catch (const std::exception& e) {
      out.remove(info.type);
      throw StoreError(what + ": " + e.what());
    }
  }
}

int StoreReader::shard_of(EntityId id) const {
  const auto& w = where();
  const auto it = w.find(id);
  return it == w.end() ? -1 : static_cast<int>(it->second.shard);
}

void StoreReader::close_datasets() {
  for (auto& shard : shards_) {
    for (ComponentReader& cr : shard->comps) cr = ComponentReader{};
    shard->file_handle.reset();  // after its datasets: the file closes when nothing in it is open
  }
}

IndexTable StoreReader::load_index(IndexSelection selection) const {
  IndexTable t;
  // One allocation per column (page faults and regrowth cost more than the reads).
  const std::size_t total = entities();
  t.entity_id.reserve(total);
  if (selection & kIndexPresence) t.presence.reserve(total);
  if (selection & kIndexStatus) t.status.reserve(total);
  for (std::size_t c = 0; c < catalog_->size(); ++c)
    t.component_names.push_back(catalog_->at(c).name);
  const auto& defs = catalog_->index_columns();
  t.columns.resize(defs.size());
  std::vector<std::unordered_map<std::string, std::int32_t>> global_codes(defs.size());
  for (std::size_t i = 0; i < defs.size(); ++i) {
    auto& col = t.columns[i];
    col.def = &defs[i];
    col.loaded = (selection & index_column_bit(i)) != 0;
    if (!col.loaded) continue;
    if (defs[i].kind == IndexColumn::Kind::kName)
      col.codes.reserve(total);
    else
      col.values.reserve(total);
    if (defs[i].kind == IndexColumn::Kind::kEnum) col.names = defs[i].values;
  }
  for (auto& sp : shards_) {
    Shard& s = *sp;
    const std::string what = s.path;
    Handle index(check(H5Gopen2(s.file(), "index", H5P_DEFAULT), what + ": open /index"));
    if (s.ids_loaded)
      t.entity_id.insert(t.entity_id.end(), s.ids.begin(), s.ids.end());
    else
      append_column(index, "entity_id", DType::kU64, s.rows, what, t.entity_id);
    if (selection & kIndexPresence) {
      bool identity = true;
      for (std::size_t b = 0; b < s.bit_to_catalog.size(); ++b)
        identity &= s.bit_to_catalog[b] == static_cast<int>(b);
      for (std::uint64_t bits : s.get_presence()) {
        if (identity) {
          t.presence.push_back(bits);
          continue;
        }
        std::uint64_t mapped = 0;
        for (std::size_t b = 0; b < s.bit_to_catalog.size(); ++b)
          if ((bits >> b & 1) && s.bit_to_catalog[b] >= 0) mapped |= 1ull << s.bit_to_catalog[b];
        t.presence.push_back(mapped);
      }
    }
    if (selection & kIndexStatus)
      append_column(index, "status", DType::kU8, s.rows, what, t.status);
    for (std::size_t i = 0; i < defs.size(); ++i) {
      auto& col = t.columns[i];
      if (!col.loaded) continue;
      const IndexColumn& d = defs[i];
      if (H5Lexists(index, d.name.c_str(), H5P_DEFAULT) <= 0)
        throw StoreError(what + ": has no index column " + d.name +
                         " (written by a product with another catalog?)");
      if (d.kind != IndexColumn::Kind::kName) {
        append_column(index, d.name.c_str(), DType::kU8, s.rows, what, col.values);
        if (d.kind == IndexColumn::Kind::kEnum) {
          const std::size_t n = d.values.size();
          for (std::size_t r = col.values.size() - s.rows; r < col.values.size(); ++r)
            if (col.values[r] >= n)
              throw StoreError(what + ": index column " + d.name + " has code " +
                               std::to_string(col.values[r]) + ", beyond its " + std::to_string(n) +
                               " names");
        }
        continue;
      }
      // Shard-local codes -> global codes.
      const auto local = h5::read_string_table(index, (d.name + "_names").c_str());
      std::vector<std::int32_t> map;
      for (const auto& n : local) {
        auto [it, inserted] =
            global_codes[i].emplace(n, static_cast<std::int32_t>(col.names.size()));
        if (inserted) col.names.push_back(n);
        map.push_back(it->second);
      }
      const std::size_t at = col.codes.size();
      append_column(index, d.name.c_str(), DType::kI32, s.rows, what, col.codes);
      bool identity = true;
      for (std::size_t k = 0; k < map.size(); ++k)
        identity &= map[k] == static_cast<std::int32_t>(k);
      const auto size = static_cast<std::int32_t>(map.size());
      for (std::size_t r = at; r < col.codes.size(); ++r) {
        const std::int32_t c = col.codes[r];
        if (c >= size || c < -1)
          throw StoreError(what + ": index column " + d.name + " has code " + std::to_string(c) +
                           " outside its name table");
        if (!identity && c >= 0) col.codes[r] = map[static_cast<std::size_t>(c)];
      }
    }
  }
  if (selection & kIndexReview) {
    const auto reviews = read_reviews(dir_);
    t.review.assign(t.entity_id.size(), 0);
    if (!reviews.empty())
      for (std::size_t i = 0; i < t.entity_id.size(); ++i)
        if (auto it = reviews.find(t.entity_id[i]); it != reviews.end())
          t.review[i] = static_cast<std::uint8_t>(it->second.verdict);
  }
  return t;
}

StoreInfo StoreReader::info() const {
  StoreInfo info;
  info.shards = shards_.size();
  info.components.resize(catalog_->size());
  for (std::size_t c = 0; c < catalog_->size(); ++c) {
    info.components[c].name = catalog_->at(c).name;
    info.components[c].schema_version = catalog_->at(c).schema.version;
    info.components[c].schema = &catalog_->at(c).schema;
  }
  for (auto& sp : shards_) {
    Shard& s = *sp;
    info.entities += s.rows;
    std::error_code ec;
    info.file_bytes += fs::file_size(s.path, ec);
    for (std::size_t bit = 0; bit < s.bit_to_catalog.size(); ++bit) {
      const int c = s.bit_to_catalog[bit];
      if (c < 0) continue;
      for (std::uint64_t p : s.get_presence()) info.components[c].entities += (p >> bit) & 1;
    }
    // Sizes on disk: walk the component groups' datasets.
    for (std::size_t c = 0; c < catalog_->size(); ++c) {
      const std::string gpath = "components/" + catalog_->at(c).schema.name;
      if (!h5::exists(s.file(), gpath)) continue;
      struct Acc {
        std::uint64_t stored = 0, raw = 0;
      } acc;
      Handle g(check(H5Gopen2(s.file(), gpath.c_str(), H5P_DEFAULT), gpath));
      H5Lvisit(
          g, H5_INDEX_NAME, H5_ITER_NATIVE,
          [](hid_t grp, const char* name, const H5L_info_t*, void* p) -> herr_t {
            const hid_t o = H5Oopen(grp, name, H5P_DEFAULT);
            if (o < 0) return 0;
            if (H5Iget_type(o) == H5I_DATASET) {
              auto* a = static_cast<Acc*>(p);
              a->stored += H5Dget_storage_size(o);
              const hid_t sp = H5Dget_space(o), t = H5Dget_type(o);
              a->raw +=
                  static_cast<std::uint64_t>(H5Sget_simple_extent_npoints(sp)) * H5Tget_size(t);
              H5Sclose(sp);
              H5Tclose(t);
            }
            H5Oclose(o);
            return 0;
          },
          &acc);
      info.components[c].stored_bytes += acc.stored;
      info.components[c].raw_bytes += acc.raw;
    }
  }
  auto status = load_index(kIndexStatus).status;
  for (auto st : status) info.failed += st != 0;
  return info;
}

void StoreReader::verify() {
  EntityRecord rec;
  for (EntityId id : ids()) read(id, rec);
}

}  // namespace freehoi
