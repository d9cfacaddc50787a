// The contacts graph (`freehoi contacts STORE --out STORE2`): every sample of a store that has
// ObjectPoints and HandVertices gets ContactMaps (the paper's four-stage algorithm) and
// PartContacts (17 parts and the 7-bit label, with the part labels of the hand model its
// HandVertices name); every other sample is copied as it is. Components already there are
// recomputed.
//
//   StoreSource -> contact_map -> part_contacts -> store
#pragma once

#include <string>
#include <vector>

#include "engine/store/write_options.hpp"
#include "systems/contact/contact_map.hpp"

namespace freehoi {

struct ContactsOptions {
  std::string input_store, out_store;
  bool resume = false;
  ContactMapSettings settings;
  int part_min_vertices = 1;  // vertices in contact for a part to count
  int threads = 0;
  bool progress = true;
  WriteOptions write;
};

struct ContactsResult {
  std::size_t read = 0, written = 0, with_contacts = 0, failed = 0, skipped = 0;
  std::vector<std::string> duplicates;
  bool interrupted = false;
};

ContactsResult compute_contacts(const ContactsOptions& options);

}  // namespace freehoi
