#include "systems/contact/part_contacts.hpp"

#include "components/contact_maps.hpp"
#include "components/hand_vertices.hpp"
#include "components/part_contacts.hpp"
#include "systems/hand/hand_parts.hpp"

namespace freehoi {

System make_part_contacts_system(std::shared_ptr<const HandModel> model, int min_vertices) {
  auto fixed = model ? std::make_shared<const std::vector<int>>(label_hand_parts(*model)) : nullptr;
  const std::string fixed_name = model ? model->name : "";
  System s = make_system(
      "part_contacts", [fixed, fixed_name, min_vertices](
                           const ContactMaps& maps, const HandVertices& hand, PartContacts& out) {
        std::shared_ptr<const LabelledHand> named;
        const std::vector<int>* labels = fixed.get();
        if (fixed && hand.model != fixed_name)
          throw ComponentError("HandVertices", "come from hand model " + hand.model +
                                                   ", the parts are labelled on " + fixed_name);
        if (!fixed) {
          try {
            named = labelled_hand(hand.model);
          } catch (const std::exception& e) {
            throw ComponentError("HandVertices", "hand model '" + hand.model + "': " + e.what());
          }
          labels = &named->labels;
        }
        if (maps.hand.size() != labels->size())
          throw ComponentError("ContactMaps", "hand map has " + std::to_string(maps.hand.size()) +
                                                  " values for " + std::to_string(labels->size()) +
                                                  " hand vertices");
        out = part_contacts_from_map(*labels, maps.hand, min_vertices);
      });
  s.settings = {
      {"model", model ? nlohmann::json(fixed_name) : nlohmann::json("named by HandVertices")},
      {"min_vertices", min_vertices}};
  return s;
}

}  // namespace freehoi
