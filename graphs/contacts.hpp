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

#include "engine/run_settings.hpp"
#include "systems/contact/contact_map.hpp"

namespace freehoi {

struct ContactsOptions {
  std::string input_store;
  std::string out_store;
  ContactMapSettings settings;
  int part_min_vertices = 1;  // vertices in contact for a part to count
  RunSettings run;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("input_store", s.input_store, "store of samples (ObjectPoints, HandVertices)");
    v("out_store", s.out_store, "the store written");
    v("settings", s.settings, "the contact-map algorithm's parameters");
    v("part_min_vertices", s.part_min_vertices, "vertices in contact for a part to count");
    v("run", s.run, "");
  }
};

struct ContactsResult {
  std::size_t read = 0, written = 0, with_contacts = 0, failed = 0, skipped = 0;
  std::vector<std::string> duplicates;
  bool interrupted = false;
};

ContactsResult compute_contacts(const ContactsOptions& options);

}  // namespace freehoi
