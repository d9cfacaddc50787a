#include "systems/caption/captions_system.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/captions.hpp"
#include "components/clip_meta.hpp"
#include "components/part_contacts.hpp"
#include "systems/caption/dsc.hpp"

namespace freehoi {

System make_captions_system(const std::string& dsc_dir) {
  System s = make_system("captions", [dsc_dir](const ClipMeta& meta, const PartContacts& contacts,
                                               Captions& out) {
    out = Captions{};
    out.ssc = ssc_of(meta);
    std::string rejection;
    if (!dsc_dir.empty()) {
      const std::filesystem::path file = std::filesystem::path(dsc_dir) / (meta.video_id + ".json");
      if (std::filesystem::exists(file)) {
        std::ifstream in(file, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        if (!in && !in.eof())
          throw ComponentError("Captions", "cannot read the DSC answer " + file.string());
        const DscCheck check = validate_dsc(text.str(), &out);
        if (check.ok) return;
        rejection = (check.key.empty() ? "" : check.key + ": ") + check.reason;
      }
    }
    rule_dsc(contacts, meta, out);
    out.dsc_rejection = rejection;
  });
  s.settings = {{"dsc_dir", dsc_dir}, {"default", kDscRuleBased}};
  return s;
}

}  // namespace freehoi
