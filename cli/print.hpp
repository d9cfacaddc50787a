// Small pieces of output several commands print the same way.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace freehoi {

// 1.40 MiB, 415 B, ...
std::string human_bytes(std::uint64_t bytes);

// "not stored: entity ID (KEY): ..." for each entity a run did not store.
void print_duplicates(const std::vector<std::string>& duplicates);

struct StoreSummary;
// What `freehoi info STORE` prints of one store.
void print_store_summary(const StoreSummary& summary);

// After a Ctrl-C: the store is closed and consistent; returns kExitInterrupted.
int report_interrupted(const std::string& store);

}  // namespace freehoi
