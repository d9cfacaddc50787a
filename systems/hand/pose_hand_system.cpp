#include "systems/hand/pose_hand_system.hpp"

#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"

namespace freehoi {

System make_pose_hand_system(std::shared_ptr<const HandModel> model) {
  System s = make_system("pose_hand", [model](const ManoParams& p, HandVertices& hv, Joints21& j) {
    for (float x : p.beta)
      if (!std::isfinite(x)) throw ComponentError("ManoParams", "beta is not finite");
    for (float x : p.hand_pose)
      if (!std::isfinite(x)) throw ComponentError("ManoParams", "hand_pose is not finite");
    if (p.side != static_cast<std::uint8_t>(model->side))
      throw ComponentError("ManoParams", std::string("side is ") + (p.side ? "left" : "right") +
                                             ", the hand model " + model->name + " is not");
    const HandPose pose = pose_hand(*model, p);
    hv.vertices = pose.vertices;
    hv.model = model->name;
    j.joints = pose.joints;
  });
  s.settings = {{"model", model->name}};
  return s;
}

}  // namespace freehoi
