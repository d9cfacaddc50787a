#include "graphs/hoi_demo.hpp"

#include <random>

#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "components/failure.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/source_file.hpp"
#include "engine/cancellation.hpp"
#include "engine/progress.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/contact/part_contacts.hpp"
#include "systems/hand/pose_hand_system.hpp"
#include "systems/hand/scripted_placement.hpp"

namespace freehoi {

namespace {

class ObjectsSource final : public EntitySource {
 public:
  ObjectsSource(StoreReader& reader, double size_m) : reader_(reader), size_m_(size_m) {
    for (EntityId id : reader.ids()) ids_.push_back(id);
  }
  bool next(EntityRecord& out) override {
    while (true) {
      if (action_ == 0) {
        if (next_ == ids_.size()) return false;
        object_ = EntityRecord(ids_[next_++]);
        reader_.read(object_.id(), object_);
        if (!object_.find<ObjectMesh>() || !object_.find<ObjectPoints>() || object_.find<Failure>()) continue;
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
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(ids_.size() * scripted_actions().size()); }

 private:
  // Centre the object's box at the origin and scale its longest side to size_m.
  void rescale() {
    ObjectMesh& m = *object_.find<ObjectMesh>();
    ObjectPoints& p = *object_.find<ObjectPoints>();
    const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff(), hi = m.vertices.colwise().maxCoeff();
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

class Sink final : public EntitySink {
 public:
  Sink(StoreWriter& w, Progress& p, HoiDemoResult& r) : w_(w), p_(p), r_(r) {}
  void consume(EntityRecord& e) override {
    w_.add(e);
    ++r_.written;
    if (e.find<Failure>()) ++r_.failed;
    p_.tick();
  }

 private:
  StoreWriter& w_;
  Progress& p_;
  HoiDemoResult& r_;
};

// Uniform noise on the hand pose and translation, seeded by the entity id (thread-count
// independent).
System make_perturb_pose_system(double pose_rad, double transl_m, std::uint64_t seed) {
  return make_system("perturb_pose", [=](EntityId id, ManoParams& p) {
    std::mt19937_64 rng(id ^ seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& a : p.hand_pose) a += static_cast<float>(pose_rad * u(rng));
    for (auto& t : p.transl) t += static_cast<float>(transl_m * u(rng));
  });
}

}  // namespace

HoiDemoResult build_hoi_demo(const HoiDemoOptions& o) {
  HoiDemoResult result;
  auto model = std::make_shared<const HandModel>(load_hand_model(o.hand));
  StoreReader reader(o.objects_store, component_catalog());
  ObjectsSource source(reader, o.object_size_m);
  StoreWriter writer(o.out_store, component_catalog(), OpenMode::kCreate, o.write);
  Scheduler scheduler;
  scheduler.add(make_scripted_placement_system(model));
  if (o.pose_noise_rad > 0 || o.translation_noise_m > 0)
    scheduler.add(make_perturb_pose_system(o.pose_noise_rad, o.translation_noise_m, o.seed));
  scheduler.add(make_pose_hand_system(model));
  scheduler.add(make_contact_map_system());
  scheduler.add(make_part_contacts_system(model));
  Progress progress("hoi-demo", source.size_hint(), 1.0, o.progress);
  Sink sink(writer, progress, result);
  RunOptions run;
  run.threads = o.threads;
  run.should_stop = [] { return interrupted(); };
  scheduler.run_streaming(source, sink, run);
  writer.close();
  progress.finish();
  result.interrupted = interrupted();
  return result;
}

}  // namespace freehoi
