// Review decisions (`freehoi review`, the paper's manual inspection) kept beside a store's
// shards, append-only:
//
//   STORE/reviews/review-NNNNNN.h5, one file per commit, never rewritten once it exists: written
//   to a .tmp file, fsynced, then hard-linked to its final name (link() fails rather than
//   replace a file) and the .tmp removed. Each holds rows of
//     entity_id    uint64 (n)
//     verdict      uint8  (n)   0 none, 1 accepted, 2 rejected (attribute "values" names them)
//     note         variable-length UTF-8 strings (n)
//     time_unix_s  int64  (n)   when the reviewer decided (seconds since 1970, UTC)
//   with root attributes freehoi_format = "freehoi-review-shard" and format_version = 1.
//
// A later decision about an entity overrides every earlier one (files in number order, rows in
// order): a decision is the whole state (verdict and note), not an edit. h5py reads the files
// directly; `freehoi query STORE --where review=accepted` sees the effective verdicts.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/entity.hpp"

namespace freehoi {

enum class ReviewVerdict : std::uint8_t { kNone = 0, kAccepted = 1, kRejected = 2 };

// "none", "accepted", "rejected"; parse_review_verdict throws std::invalid_argument otherwise.
const char* review_verdict_name(ReviewVerdict v);
ReviewVerdict parse_review_verdict(const std::string& name);

struct ReviewDecision {
  EntityId id = kNullEntity;
  ReviewVerdict verdict = ReviewVerdict::kNone;
  std::string note;  // free text, UTF-8
  std::int64_t time_unix_s = 0;
};

// Writes `decisions` as the next review shard of the store at `store_dir` (creating
// STORE/reviews/) and returns its path. Throws h5::StoreError (with errno for disk full or a
// read-only store) on failure; an existing review shard is never touched.
std::string append_review_shard(const std::string& store_dir,
                                const std::vector<ReviewDecision>& decisions);

// Every review shard of the store, oldest first ([] when it has none).
std::vector<std::string> review_shard_paths(const std::string& store_dir);

// The effective decision of every reviewed entity. Throws h5::StoreError naming the file and
// what is wrong for a corrupt or foreign review shard.
std::unordered_map<EntityId, ReviewDecision> read_reviews(const std::string& store_dir);

}  // namespace freehoi
