// The product's catalog: every persistable component, in the order that fixes the presence
// bits of the store index (append new components at the end, never reorder), and the index
// columns derived from them (engine/index_column.hpp):
//
//   column           query key  kind   filled from
//   action_group     group      name   ClipMeta.action_group
//   object_category  object     name   ClipMeta.object_noun, else SourceFile.category
//   label7           label      7 bits PartContacts.label7
//   split            split      enum   Split.split (none, train, val, test)
//
// (the engine adds entity_id, presence, status and source_key itself).
#pragma once

#include "components/camera.hpp"
#include "components/captions.hpp"
#include "components/clip_meta.hpp"
#include "components/contact_maps.hpp"
#include "components/contact_zone.hpp"
#include "components/frame_pair.hpp"
#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"
#include "components/mano_params.hpp"
#include "components/masks.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/part_contacts.hpp"
#include "components/predicted_contacts.hpp"
#include "components/quality.hpp"
#include "components/reconstruction_quality.hpp"
#include "components/split.hpp"
#include "components/text_features.hpp"
#include "engine/catalog.hpp"
#include "engine/failure.hpp"
#include "engine/provenance.hpp"
#include "engine/source_file.hpp"

namespace freehoi {

const ComponentCatalog& component_catalog();

}  // namespace freehoi
