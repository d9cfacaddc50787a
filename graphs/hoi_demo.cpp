#include "graphs/hoi_demo.hpp"

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_source.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/caption/captions_system.hpp"
#include "systems/contact/part_contacts.hpp"
#include "systems/hand/perturb_pose.hpp"
#include "systems/hand/pose_hand_system.hpp"
#include "systems/hand/scripted_placement.hpp"

namespace freehoi {

namespace {

// Each object of the store once per scripted action, rescaled. Keeps a reference to the
// reader, which must outlive it.
class ObjectsSource final : public EntitySource {
 public:
  ObjectsSource(StoreReader& reader, double size_m)
      : reader_(reader), size_m_(size_m), ids_(reader.ids()) {}
  bool next(EntityRecord& out) override {
    while (true) {
      if (action_ == 0) {
        if (next_ == ids_.size()) return false;
        object_ = EntityRecord(ids_[next_++]);
        reader_.read(object_.id(), object_);
        if (!object_.find<ObjectMesh>() || !object_.find<ObjectPoints>() || object_.find<Failure>())
          continue;
        rescale();
      }
      const std::string& action = scripted_actions()[action_];
      action_ = (action_ + 1) % scripted_actions().size();
      SourceFile src = *object_.find<SourceFile>();
      src.key += "#" + action;
      out.set_id(entity_id_from_key(src.key));
      ClipMeta meta;
      meta.action_group = action;
      meta.object_noun = src.category;
      meta.label = action + " the " + src.category;
      meta.template_label = action + " [something]";
      out.emplace(src);
      out.emplace(meta);
      out.emplace(*object_.find<ObjectMesh>());
      out.emplace(*object_.find<ObjectPoints>());
      return true;
    }
  }
  std::int64_t size_hint() const override {
    return static_cast<std::int64_t>(ids_.size() * scripted_actions().size());
  }

 private:
  // Centre the object's box at the origin and scale its longest side to size_m.
  void rescale() {
    ObjectMesh& m = *object_.find<ObjectMesh>();
    ObjectPoints& p = *object_.find<ObjectPoints>();
    const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff(),
                             hi = m.vertices.colwise().maxCoeff();
    const Eigen::RowVector3f centre = 0.5f * (lo + hi);
    const float k = static_cast<float>(size_m_) / std::max((hi - lo).maxCoeff(), 1e-9f);
    m.vertices = (m.vertices.rowwise() - centre) * k;
    p.centre_m = ((p.centre_m.transpose() - centre) * k).transpose();
    p.scale_m *= k;
  }
  StoreReader& reader_;
  double size_m_;
  std::vector<EntityId> ids_;
  std::size_t next_ = 0, action_ = 0;
  EntityRecord object_;
};

}  // namespace

HoiDemoResult build_hoi_demo(const HoiDemoOptions& o) {
  auto model = std::make_shared<const HandModel>(load_hand_model(o.hand));
  const bool place = o.samples_store.empty();
  Scheduler graph;
  if (place) graph.add(make_scripted_placement_system(model));
  if (place && o.refine) graph.add(make_refine_hand_system(model, o.refinement));
  if (o.pose_noise_rad > 0 || o.translation_noise_m > 0)
    graph.add(make_perturb_pose_system(o.pose_noise_rad, o.translation_noise_m, o.seed));
  graph.add(make_pose_hand_system(model));
  graph.add(make_contact_map_system());
  graph.add(make_part_contacts_system(model));
  graph.add(make_captions_system());  // SSC and the rule-based DSC: what TOUCH trains on

  StoreReader reader(place ? o.objects_store : o.samples_store, component_catalog());
  ObjectsSource objects(reader, o.object_size_m);
  StoreSource samples(
      reader, {"SourceFile", "ClipMeta", "ObjectMesh", "ObjectPoints", "ManoParams", "Failure"});
  EntitySource& source = place ? static_cast<EntitySource&>(objects) : samples;
  StoreWriter store(o.out_store, component_catalog(), OpenMode::kCreate, o.write);
  PipelineOptions run;
  run.name = "hoi-demo";
  run.progress = o.progress;
  run.run.threads = o.threads;
  run.run.batch = 1;  // refinement makes each sample ~0.5 s: spread them over the cores
  const PipelineSummary s = run_to_store(graph, source, store, run);
  return {s.stored, s.failed, s.interrupted};
}

}  // namespace freehoi
