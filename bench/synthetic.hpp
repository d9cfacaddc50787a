// Synthetic entities for benchmarks: sizes and contents chosen, deterministic.
#pragma once

#include <cstdint>

#include "engine/entity_record.hpp"

namespace freehoi::bench {

// An entity of about `bytes` bytes: ObjectPoints with bytes/24 points and normals (a smooth,
// moderately compressible surface), plus small ClipMeta, Camera, ManoParams, PartContacts,
// Split and SourceFile components.
void make_synthetic_entity(EntityRecord& e, std::uint64_t i, std::size_t bytes);

// A tiny entity for index benchmarks: ClipMeta (action group of 12, object noun of 40),
// PartContacts (random 7-bit label), Split.
void make_index_entity(EntityRecord& e, std::uint64_t i);

}  // namespace freehoi::bench
