// The entity source of the scripted-interaction graphs (hoi-demo, synth-hoi): the objects of an
// import-meshes store, each rescaled to hand size, paired with the scripted action groups.
//
// One pass visits every usable object (ObjectMesh and ObjectPoints, no Failure) in the store's
// id order and, for each, every scripted action (poke, push, lift), one entity each:
//   key  "<object key>#<action>"            in the first pass
//        "<object key>#<action>#<pass>"     in later passes (pass = 1, 2, ...)
// with SourceFile (that key), ClipMeta (video id = the key, action group, noun = the object's
// category, label
// "<action> the <category>") and the object's ObjectMesh and ObjectPoints, centred on their
// box and scaled so the longest side is `object_size_m` (0: the size the store gives, as
// synth-objects' real-size objects want).
// `samples` 0: one pass; else exactly `samples` entities over as many passes as that takes.
#pragma once

#include <cstdint>

#include "engine/entity_record.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_reader.hpp"

namespace freehoi {

// Keeps a reference to `reader`, which must outlive it.
class ObjectActionsSource final : public EntitySource {
 public:
  ObjectActionsSource(StoreReader& reader, double object_size_m, std::int64_t samples = 0);
  bool next(EntityRecord& out) override;
  std::int64_t size_hint() const override;

 private:
  bool load_next_object();  // false when a pass ends
  void rescale();

  StoreReader& reader_;
  double size_m_;
  std::int64_t samples_, emitted_ = 0;
  std::vector<EntityId> ids_;
  std::size_t next_ = 0, action_ = 0;
  int pass_ = 0;
  bool usable_in_pass_ = false, have_object_ = false;
  EntityRecord object_;
};

}  // namespace freehoi
