#include "systems/contact/part_contacts.hpp"

#include "components/contact_maps.hpp"
#include "components/hand_vertices.hpp"
#include "components/part_contacts.hpp"
#include "systems/hand/hand_parts.hpp"

namespace freehoi {

System make_part_contacts_system(std::shared_ptr<const HandModel> model, int min_vertices) {
  auto labels = std::make_shared<const std::vector<int>>(label_hand_parts(*model));
  System s = make_system("part_contacts", [model, labels, min_vertices](const ContactMaps& maps, const HandVertices& hand,
                                                                         PartContacts& out) {
    if (hand.model != model->name)
      throw ComponentError("HandVertices", "come from hand model " + hand.model + ", the parts are labelled on " + model->name);
    if (maps.hand.size() != labels->size())
      throw ComponentError("ContactMaps", "hand map has " + std::to_string(maps.hand.size()) + " values for " +
                                              std::to_string(labels->size()) + " hand vertices");
    out = part_contacts_from_map(*labels, maps.hand, min_vertices);
  });
  s.settings_json = "{\"model\":\"" + model->name + "\",\"min_vertices\":" + std::to_string(min_vertices) + "}";
  return s;
}

}  // namespace freehoi
