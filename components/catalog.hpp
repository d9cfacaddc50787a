// The catalog of every persistable component. Their order fixes the presence bits of the store
// index: append new components at the end, never reorder.
#pragma once

#include "components/camera.hpp"
#include "components/captions.hpp"
#include "components/clip_meta.hpp"
#include "components/contact_maps.hpp"
#include "components/failure.hpp"
#include "components/frame_pair.hpp"
#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"
#include "components/mano_params.hpp"
#include "components/masks.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/part_contacts.hpp"
#include "components/provenance.hpp"
#include "components/quality.hpp"
#include "components/source_file.hpp"
#include "components/split.hpp"
#include "components/text_features.hpp"
#include "engine/component_info.hpp"

// X(Type) for every persistable component, in presence-bit order.
#define FREEHOI_COMPONENTS(X)                                                        \
  X(SourceFile) X(ClipMeta) X(FramePair) X(Masks) X(ObjectMesh) X(ObjectPoints)    \
  X(Camera) X(ManoParams) X(HandVertices) X(Joints21) X(ContactMaps) X(PartContacts) \
  X(Captions) X(TextFeatures) X(Split) X(Quality) X(Failure) X(Provenance)

namespace freehoi {

const ComponentCatalog& component_catalog();

}  // namespace freehoi
