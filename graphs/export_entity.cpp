#include "graphs/export_entity.hpp"

#include <stdexcept>

#include "components/catalog.hpp"
#include "components/contact_zone.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "engine/failure.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/mesh/export_mesh.hpp"
#include "systems/mesh/pcd_file.hpp"
#include "systems/render/previews.hpp"

namespace freehoi {

namespace {

EntityRecord read_entity(const std::string& store, EntityId id) {
  StoreReader reader(store, component_catalog());
  if (!reader.contains(id))
    throw std::runtime_error("store " + store + " has no entity " + std::to_string(id));
  EntityRecord rec(id);
  reader.read(id, rec);
  return rec;
}

[[noreturn]] void lacks(EntityId id, const std::string& what) {
  throw std::runtime_error("entity " + std::to_string(id) + " has no " + what);
}

}  // namespace

ExportedFile export_entity(const std::string& store, EntityId id, const std::string& format,
                           const std::string& cloud, std::string out) {
  const EntityRecord rec = read_entity(store, id);
  if (out.empty()) out = std::to_string(id) + (format == "pcd" ? "." + cloud : "") + "." + format;
  if (format == "pcd") {
    PointCloudData data;
    if (cloud == "object") {
      const auto* p = rec.find<ObjectPoints>();
      if (!p) lacks(id, "ObjectPoints");
      data.points = (p->points * p->scale_m).rowwise() + p->centre_m.transpose();
      data.normals = p->normals;
    } else {
      const auto* z = rec.find<ContactZone>();
      if (!z) lacks(id, "ContactZone (reconstruct writes it)");
      data.points = z->points_m;
      data.normals = z->normals;
    }
    write_pcd(out, data);
    return {out, static_cast<long long>(data.points.rows()), 0};
  }
  const auto* mesh = rec.find<ObjectMesh>();
  if (!mesh) {
    const Failure* f = rec.find<Failure>();
    lacks(id, "ObjectMesh" + (f ? " (it failed: " + failure_line(id, "", *f) + ")" : ""));
  }
  export_mesh_file(*mesh, out, format);
  return {out, static_cast<long long>(mesh->vertices.rows()),
          static_cast<long long>(mesh->faces.rows())};
}

std::string render_entity_png(const std::string& store, EntityId id, std::string out,
                              int view_size_px) {
  const EntityRecord rec = read_entity(store, id);
  if (out.empty()) out = std::to_string(id) + ".png";
  write_png(out, render_entity(rec, view_size_px));
  return out;
}

}  // namespace freehoi
