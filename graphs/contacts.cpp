#include "graphs/contacts.hpp"

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_source.hpp"
#include "systems/contact/part_contacts.hpp"

namespace freehoi {

ContactsResult compute_contacts(const ContactsOptions& o) {
  Scheduler graph;
  graph.add(make_contact_map_system(o.settings));
  // The part labels come from the hand model each sample's HandVertices names.
  graph.add(make_part_contacts_system(nullptr, o.part_min_vertices));
  StoreReader reader(o.input_store, component_catalog());
  StoreSource source(reader);
  StoreWriter store(o.out_store, component_catalog(), o.run);
  ContactsResult result;
  PipelineOptions run = pipeline_options("contacts", o.run);
  run.on_entity = [&](EntityRecord& e) {
    result.with_contacts += e.find<ContactMaps>() && e.find<PartContacts>() && !e.find<Failure>();
  };
  const PipelineSummary s = run_to_store(graph, source, store, run);
  result.read = s.entities + s.skipped;
  result.written = s.stored;
  result.failed = s.failed;
  result.skipped = s.skipped;
  result.duplicates = s.duplicates;
  result.interrupted = s.interrupted;
  return result;
}

}  // namespace freehoi
