#include "components/catalog.hpp"

#include "engine/catalog_entries.hpp"

namespace freehoi {

namespace {

std::vector<IndexColumn> index_columns() {
  using Kind = IndexColumn::Kind;
  return {
      {.name = "action_group",
       .key = "group",
       .kind = Kind::kName,
       .doc = "the WildO2 action group (ClipMeta)",
       .name_of = [](const ComponentAccess& e) -> std::string {
         const auto* clip = e.find<ClipMeta>();
         return clip ? clip->action_group : "";
       }},
      {.name = "object_category",
       .key = "object",
       .kind = Kind::kName,
       .doc = "the object category (ClipMeta's noun, else SourceFile's category)",
       .name_of = [](const ComponentAccess& e) -> std::string {
         if (const auto* clip = e.find<ClipMeta>(); clip && !clip->object_noun.empty())
           return clip->object_noun;
         const auto* src = e.find<SourceFile>();
         return src ? src->category : "";
       }},
      {.name = "label7",
       .key = "label",
       .kind = Kind::kBits,
       .bits = 7,
       .doc = "the 7-bit part-contact label (PartContacts)",
       .code_of = [](const ComponentAccess& e) -> std::uint8_t {
         const auto* parts = e.find<PartContacts>();
         return parts ? parts->label7 : 0;
       }},
      {.name = "split",
       .key = "split",
       .kind = Kind::kEnum,
       .values = {"none", "train", "val", "test"},
       .doc = "the dataset split (Split)",
       .code_of = [](const ComponentAccess& e) -> std::uint8_t {
         const auto* s = e.find<Split>();
         return s ? s->split : 0;
       }},
  };
}

}  // namespace

const ComponentCatalog& component_catalog() {
  static const ComponentCatalog catalog(
      catalog_entries<SourceFile, ClipMeta, FramePair, Masks, ObjectMesh, ObjectPoints, Camera,
                      ManoParams, HandVertices, Joints21, ContactZone, ContactMaps, PartContacts,
                      Captions, TextFeatures, Split, Quality, Failure, Provenance,
                      PredictedContacts, ReconstructionQuality>(),
      index_columns());
  return catalog;
}

}  // namespace freehoi
