#include "graphs/generate.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include "components/captions.hpp"
#include "components/catalog.hpp"
#include "components/split.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/contact/part_contacts.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/data/feature_file.hpp"
#include "systems/eval/penetration_quality.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/hand/pose_hand_system.hpp"
#include "systems/touch/generate_system.hpp"
#include "systems/touch/model_points.hpp"
#include "systems/touch/run_vocabulary.hpp"
#include "systems/touch/touch_data.hpp"
#include "systems/touch/tta_system.hpp"

namespace freehoi {
namespace {

// The inputs, K times each. Keeps a reference to the reader, which must outlive it.
class GenerationSource final : public EntitySource {
 public:
  // vocabulary: the run's (run_vocabulary.hpp), or null: captions are not checked against it.
  GenerationSource(StoreReader& reader, const GenerateOptions& o,
                   std::shared_ptr<CaptionFeatureHandoff> handoff,
                   const std::set<std::string>* vocabulary)
      : reader_(reader), o_(o), handoff_(std::move(handoff)), vocabulary_(vocabulary) {
    unseen_.known = vocabulary != nullptr;
    if (handoff_) {
      // Either layout: a vector or the tokens per caption (the generator checks them against
      // what the run was trained on).
      ssc_ = read_feature_sequences(o.text_features, "ssc").rows;
      dsc_ = read_feature_sequences(o.text_features, "dsc").rows;
    }
    const std::uint8_t want = o.split == "train"  ? static_cast<std::uint8_t>(SplitKind::kTrain)
                              : o.split == "test" ? static_cast<std::uint8_t>(SplitKind::kTest)
                                                  : 0;
    const std::vector<std::string> only{"Split"};
    for (EntityId id : reader.ids()) {
      if (want != 0 && o.text.empty()) {
        EntityRecord r(id);
        reader.read(id, r, &only);
        const auto* s = r.find<Split>();
        if (!s || s->split != want) continue;
      }
      ids_.push_back(id);
    }
  }
  bool next(EntityRecord& out) override {
    if (next_ == ids_.size()) return false;
    const EntityId id = ids_[next_];
    const int k = k_;
    if (++k_ == o_.samples) k_ = 0, ++next_;
    static const std::vector<std::string> kept{"SourceFile",   "ClipMeta", "ObjectMesh",
                                               "ObjectPoints", "Captions", "Split"};
    reader_.read(id, out, &kept);
    auto* src = out.find<SourceFile>();
    std::string key = src ? src->key : std::to_string(id);
    if (!o_.text.empty()) {
      key += "#text:" + o_.text;
      Captions c;
      c.ssc = c.dsc_general = o_.text;
      c.dsc_source = "user text";
      c.dsc_hand_contact = hand_parts_in_text(o_.text);
      out.emplace(c);
    }
    if (vocabulary_ && k == 0)
      if (const auto* c = out.find<Captions>()) unseen_.check(*vocabulary_, {c->ssc, dsc_text(*c)});
    if (k > 0 || !o_.text.empty()) {
      if (k > 0) key += "#sample" + std::to_string(k);
      out.set_id(entity_id_from_key(key));
      SourceFile s = src ? *src : SourceFile{};
      s.key = key;
      out.emplace(s);
    }
    // The source sample's caption features, for the generate system (absent: it fails the
    // entity with a TextFeatures error).
    if (handoff_) {
      const auto a = ssc_.find(id), b = dsc_.find(id);
      if (a != ssc_.end() && b != dsc_.end()) {
        CaptionFeatures f;
        f.ssc.assign(a->second.data(), a->second.data() + a->second.size());
        f.dsc.assign(b->second.data(), b->second.data() + b->second.size());
        handoff_->put(out.id(), std::move(f));
      }
    }
    return true;
  }
  std::int64_t size_hint() const override {
    return static_cast<std::int64_t>(ids_.size()) * o_.samples;
  }
  const UnseenWords& unseen() const { return unseen_; }

 private:
  StoreReader& reader_;
  const GenerateOptions& o_;
  std::shared_ptr<CaptionFeatureHandoff> handoff_;
  const std::set<std::string>* vocabulary_;
  UnseenWords unseen_;
  FeatureTable ssc_, dsc_;
  std::vector<EntityId> ids_;
  std::size_t next_ = 0;
  int k_ = 0;
};

}  // namespace

GenerateResult generate_store(const GenerateOptions& o) {
  if (o.captions_store.empty() == o.objects_store.empty())
    throw std::runtime_error("generate: give --captions STORE, or --objects STORE with --text");
  if (!o.objects_store.empty() && o.text.empty())
    throw std::runtime_error("generate: --objects needs --text");
  if (o.samples < 1) throw std::runtime_error("generate: --samples must be at least 1");
  if (!(o.guidance >= 0) || !std::isfinite(o.guidance))
    throw std::runtime_error("generate: --guidance must be a finite weight, at least 0");
  if (o.split != "train" && o.split != "test" && o.split != "all")
    throw std::runtime_error("generate: --split must be train, test or all");
  const std::string model_run = model_run_dir(o.model_run);  // a run, or a shipped model's name
  auto generator = std::make_shared<const TouchGenerator>(model_run, o.hand, o.checkpoint);
  auto model = std::make_shared<const HandModel>(load_hand_model(o.hand));
  Scheduler graph;
  if (o.tta_refinement.iterations < 1)
    throw std::runtime_error("generate: --tta-iterations must be at least 1");
  std::shared_ptr<CaptionFeatureHandoff> handoff;
  if (!o.text_features.empty()) {
    if (!o.text.empty())
      throw std::runtime_error(
          "generate: --text-features gives features per captions-store sample; it does not go "
          "with --text");
    handoff = std::make_shared<CaptionFeatureHandoff>();
  }
  if (!o.baseline.empty() && o.baseline != "contactgen")
    throw std::runtime_error("generate: --baseline must be contactgen (or not given), not '" +
                             o.baseline + "'");
  // The cloud the model was trained on: another count is drawn anew from the mesh.
  graph.add(make_model_points_system(generator->config().object_points, o.seed));
  if (o.baseline == "contactgen") {
    graph.add(make_contactgen_system(generator, model, o.seed, handoff));
    graph.add(make_tta_system(model, contactgen_settings(o.tta_refinement.iterations)));
  } else {
    graph.add(make_touch_generate_system(generator, o.seed, handoff, o.refiner, o.guidance));
    if (o.tta) graph.add(make_tta_system(model, o.tta_refinement));
  }
  if (o.push_out.enabled || o.contact_closing.enabled)
    graph.add(make_settle_contact_system(model, o.push_out, o.contact_closing));
  graph.add(make_pose_hand_system(model));
  graph.add(make_contact_map_system());
  graph.add(make_part_contacts_system(model));
  graph.add(make_penetration_quality_system(model, ""));  // Quality: pd_cm, pv_cm3, contact

  StoreReader reader(o.captions_store.empty() ? o.objects_store : o.captions_store,
                     component_catalog());
  // Captions with words no training caption had (built-in text encoder only): said once.
  const std::optional<std::set<std::string>> vocabulary =
      o.text_features.empty() ? read_run_vocabulary(model_run) : std::nullopt;
  GenerationSource source(reader, o, handoff, vocabulary ? &*vocabulary : nullptr);
  StoreWriter store(o.out_store, component_catalog(), o.run);
  const PipelineSummary s =
      run_to_store(graph, source, store, pipeline_options("generate", o.run, 1));
  GenerateResult result;
  result.written = s.stored;
  result.failed = s.failed;
  result.interrupted = s.interrupted;
  if (!s.interrupted) result.physics = summarize_penetration(o.out_store, "");
  result.refined = o.baseline.empty() && o.refiner && generator->has_refiner();
  result.unseen = source.unseen();
  return result;
}

}  // namespace freehoi
