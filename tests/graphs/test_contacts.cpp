// `freehoi contacts STORE --out STORE2`: samples with ObjectPoints and HandVertices get the
// contact maps and part contacts the systems compute; other samples are copied unchanged.
#include <gtest/gtest.h>

#include "components/catalog.hpp"
#include "engine/entity_json.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "graphs/hoi_demo.hpp"
#include "product_util.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/hand/hand_parts.hpp"

namespace freehoi {
namespace {

TEST(Contacts, CommandComputesMapsAndPartsAndCopiesTheRest) {
  test::TempDir dir;
  ASSERT_EQ(test::import_ball_store(dir, 0.04, 3, 1000), 0u);
  HoiDemoOptions h;
  h.objects_store = dir / "objects";
  h.out_store = dir / "hoi";
  h.run.progress = false;
  ASSERT_EQ(build_hoi_demo(h).written, 3u);
  // The input: the demo's samples without their contacts, a sample without a hand, and one
  // that failed before.
  {
    StoreReader in(dir / "hoi", component_catalog());
    StoreWriter w(dir / "in", component_catalog(), OpenMode::kCreate);
    for (EntityId id : in.ids()) {
      EntityRecord e;
      in.read(id, e);
      e.remove(component_type_id<ContactMaps>());
      e.remove(component_type_id<PartContacts>());
      w.add(e);
    }
    EntityRecord handless(1);
    handless.emplace(SourceFile{"handless", "", ""});
    handless.emplace(ObjectPoints{});
    w.add(handless);
    EntityRecord failed(2);
    failed.emplace(SourceFile{"failed", "", ""});
    failed.emplace(Failure{"import_mesh", "ObjectMesh", "broken", "", "{}"});
    w.add(failed);
  }
  std::string out;
  ASSERT_EQ(test::run_command(test::freehoi_bin() + " contacts " + (dir / "in") + " --out " +
                                  (dir / "out") + " --no-progress",
                              &out),
            0)
      << out;
  EXPECT_NE(
      out.find("5 samples read, 0 already in the output, 5 written, 3 with contact maps, 1 failed"),
      std::string::npos)
      << out;
  StoreReader in(dir / "in", component_catalog()), res(dir / "out", component_catalog());
  const auto hand = labelled_hand("builtin-right");
  for (EntityId id : in.ids()) {
    EntityRecord a, b;
    in.read(id, a);
    res.read(id, b);
    const auto* pts = a.find<ObjectPoints>();
    const auto* hv = a.find<HandVertices>();
    if (!hv || a.find<Failure>()) {  // copied as it was
      EXPECT_EQ(entity_to_json(b, component_catalog()), entity_to_json(a, component_catalog()));
      continue;
    }
    const PointsXd o = (pts->points.cast<double>() * double(pts->scale_m)).rowwise() +
                       pts->centre_m.cast<double>().transpose();
    const ContactMapResult want = compute_contact_maps(o, hv->vertices.cast<double>());
    ASSERT_NE(b.find<ContactMaps>(), nullptr);
    EXPECT_EQ(b.find<ContactMaps>()->object, want.object);
    EXPECT_EQ(b.find<ContactMaps>()->hand, want.hand);
    const PartContacts parts = part_contacts_from_map(hand->labels, want.hand, 1);
    EXPECT_EQ(b.find<PartContacts>()->parts, parts.parts);
    EXPECT_EQ(b.find<PartContacts>()->label7, parts.label7);
    EXPECT_NE(parts.label7, 0);
    // Provenance: what made it before, then the two new systems.
    const auto& prov = b.find<Provenance>()->systems;
    ASSERT_EQ(prov.size(), a.find<Provenance>()->systems.size() + 2);
    EXPECT_EQ(prov[prov.size() - 2], "contact_map");
    EXPECT_EQ(prov.back(), "part_contacts");
  }
}

}  // namespace
}  // namespace freehoi
