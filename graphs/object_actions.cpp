#include "graphs/object_actions.hpp"

#include <algorithm>

#include "components/clip_meta.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "engine/failure.hpp"
#include "engine/source_file.hpp"
#include "systems/hand/scripted_placement.hpp"

namespace freehoi {

ObjectActionsSource::ObjectActionsSource(StoreReader& reader, double object_size_m,
                                         std::int64_t samples)
    : reader_(reader), size_m_(object_size_m), samples_(samples), ids_(reader.ids()) {}

std::int64_t ObjectActionsSource::size_hint() const {
  return samples_ > 0 ? samples_
                      : static_cast<std::int64_t>(ids_.size() * scripted_actions().size());
}

bool ObjectActionsSource::load_next_object() {
  while (next_ < ids_.size()) {
    object_ = EntityRecord(ids_[next_++]);
    reader_.read(object_.id(), object_);
    if (!object_.find<ObjectMesh>() || !object_.find<ObjectPoints>() || object_.find<Failure>())
      continue;
    rescale();
    usable_in_pass_ = true;
    return true;
  }
  return false;
}

bool ObjectActionsSource::next(EntityRecord& out) {
  if (samples_ > 0 && emitted_ == samples_) return false;
  if (!have_object_) {
    while (!load_next_object()) {
      // The pass is over: stop after one (samples 0), or when no object was usable.
      if (samples_ == 0 || !usable_in_pass_) return false;
      ++pass_;
      next_ = 0;
      usable_in_pass_ = false;
    }
    have_object_ = true;
  }
  const std::string& action = scripted_actions()[action_];
  action_ = (action_ + 1) % scripted_actions().size();
  if (action_ == 0) have_object_ = false;
  SourceFile src = *object_.find<SourceFile>();
  src.key += "#" + action;
  if (pass_ > 0) src.key += "#" + std::to_string(pass_);
  out.set_id(entity_id_from_key(src.key));
  ClipMeta meta;
  meta.video_id = src.key;  // the split groups by it
  meta.action_group = action;
  meta.object_noun = src.category;
  meta.label = action + " the " + src.category;
  meta.template_label = action + " [something]";
  out.emplace(src);
  out.emplace(meta);
  out.emplace(*object_.find<ObjectMesh>());
  out.emplace(*object_.find<ObjectPoints>());
  ++emitted_;
  return true;
}

// Centre the object's box at the origin and scale its longest side to size_m (0: keep its size).
void ObjectActionsSource::rescale() {
  ObjectMesh& m = *object_.find<ObjectMesh>();
  ObjectPoints& p = *object_.find<ObjectPoints>();
  const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff(),
                           hi = m.vertices.colwise().maxCoeff();
  const Eigen::RowVector3f centre = 0.5f * (lo + hi);
  const float k =
      size_m_ > 0 ? static_cast<float>(size_m_) / std::max((hi - lo).maxCoeff(), 1e-9f) : 1.0f;
  m.vertices = (m.vertices.rowwise() - centre) * k;
  p.centre_m = ((p.centre_m.transpose() - centre) * k).transpose();
  p.scale_m *= k;
}

}  // namespace freehoi
