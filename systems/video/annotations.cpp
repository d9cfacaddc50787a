#include "systems/video/annotations.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace freehoi {

namespace {

nlohmann::json parse_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string(what) + " " + path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string(what) + " " + path + ": not JSON (" + e.what() + ")");
  }
}

std::string normalized(const std::string& s) {
  std::string out;
  bool space = false;
  for (char c : s) {
    if (c == '[' || c == ']') continue;
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ', space = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

ClipBoxes clip_boxes_from_json(const nlohmann::json& frames) {
  ClipBoxes clip;
  auto bad = [&](const std::string& why) {
    clip.frames.clear();
    clip.error = why;
  };
  if (!frames.is_array()) { bad("frames are not a list"); return clip; }
  for (std::size_t f = 0; f < frames.size() && clip.error.empty(); ++f) {
    const auto& fr = frames[f];
    const std::string where = "frame entry " + std::to_string(f);
    if (!fr.is_object() || !fr.contains("name") || !fr["name"].is_string()) { bad(where + ": 'name' missing or not a string"); break; }
    const std::string name = fr["name"].get<std::string>();
    const auto slash = name.find_last_of('/');
    const std::string stem = name.substr(slash == std::string::npos ? 0 : slash + 1);
    int number = 0;
    try {
      number = std::stoi(stem);
    } catch (const std::exception&) {
      bad(where + ": frame name '" + name + "' has no frame number");
      break;
    }
    AnnotatedFrame a;
    a.index = number - 1;
    if (a.index < 0) { bad(where + ": frame number " + std::to_string(number) + " (numbers start at 1)"); break; }
    if (fr.contains("nr_instances")) {
      if (!fr["nr_instances"].is_number_integer()) { bad(where + ": 'nr_instances' is not an integer"); break; }
      a.nr_instances = fr["nr_instances"].get<int>();
    }
    if (!fr.contains("labels") || !fr["labels"].is_array()) { bad(where + ": 'labels' missing or not a list"); break; }
    for (const auto& l : fr["labels"]) {
      if (!l.is_object() || !l.contains("box2d") || !l["box2d"].is_object() || !l.contains("category") || !l["category"].is_string()) {
        bad(where + ": a label lacks box2d or category");
        break;
      }
      const auto& b = l["box2d"];
      Box2D box;
      bool ok = true;
      for (const char* k : {"x1", "y1", "x2", "y2"}) ok = ok && b.contains(k) && b[k].is_number();
      if (!ok) { bad(where + ": box2d needs numeric x1, y1, x2, y2"); break; }
      box.x1 = b["x1"].get<float>(), box.y1 = b["y1"].get<float>(), box.x2 = b["x2"].get<float>(), box.y2 = b["y2"].get<float>();
      box.category = l["category"].get<std::string>();
      if (!(box.x2 > box.x1 && box.y2 > box.y1)) { bad(where + ": box " + box.category + " has x2 <= x1 or y2 <= y1"); break; }
      a.boxes.push_back(box);
    }
    if (clip.error.empty()) clip.frames.push_back(std::move(a));
  }
  std::sort(clip.frames.begin(), clip.frames.end(), [](const AnnotatedFrame& a, const AnnotatedFrame& b) { return a.index < b.index; });
  return clip;
}

}  // namespace

namespace {

// One entry of the labels list; the reason in *why when it is unusable.
std::optional<Ssv2Label> ssv2_label_from_json(const nlohmann::json& e, std::string* why) {
  auto bad = [&](const std::string& reason) {
    *why = reason;
    return std::nullopt;
  };
  if (!e.is_object()) return bad("not an object");
  for (const char* key : {"id", "label", "template"})
    if (!e.contains(key) || !e[key].is_string()) return bad(std::string("'") + key + "' missing or not a string");
  Ssv2Label l;
  l.id = e["id"].get<std::string>();
  l.label = e["label"].get<std::string>();
  l.template_label = e["template"].get<std::string>();
  if (e.contains("placeholders")) {
    if (!e["placeholders"].is_array()) return bad("'placeholders' is not a list");
    for (const auto& p : e["placeholders"]) {
      if (!p.is_string()) return bad("'placeholders' holds a non-string");
      l.placeholders.push_back(p.get<std::string>());
    }
  }
  if (l.id.empty()) return bad("empty id");
  return l;
}

}  // namespace

std::optional<Ssv2Label> parse_ssv2_label(std::string_view json_text, std::string* why) {
  nlohmann::json e;
  try {
    e = nlohmann::json::parse(json_text.begin(), json_text.end());
  } catch (const nlohmann::json::exception& ex) {
    *why = std::string("not JSON (") + ex.what() + ")";
    return std::nullopt;
  }
  return ssv2_label_from_json(e, why);
}

ClipBoxes parse_clip_boxes(std::string_view json_text) {
  nlohmann::json frames;
  try {
    frames = nlohmann::json::parse(json_text.begin(), json_text.end());
  } catch (const nlohmann::json::exception& e) {
    ClipBoxes clip;
    clip.error = std::string("not JSON (") + e.what() + ")";
    return clip;
  }
  return clip_boxes_from_json(frames);
}

std::map<std::string, ClipBoxes> read_something_else(const std::string& path) {
  const nlohmann::json j = parse_file(path, "Something-Else boxes");
  if (!j.is_object()) throw std::runtime_error("Something-Else boxes " + path + ": expected a JSON object of video id -> frames");
  std::map<std::string, ClipBoxes> out;
  for (const auto& [video, frames] : j.items()) out[video] = clip_boxes_from_json(frames);
  return out;
}

ActionGroups::ActionGroups(const std::string& path) {
  const nlohmann::json j = parse_file(path, "action groups");
  if (!j.is_object() || !j.contains("groups") || !j["groups"].is_object())
    throw std::runtime_error("action groups " + path + ": expected {\"groups\": {group: [templates]}}");
  for (const auto& [group, templates] : j["groups"].items()) {
    if (!templates.is_array()) throw std::runtime_error("action groups " + path + ": group " + group + " is not a list");
    for (const auto& t : templates) {
      if (!t.is_string()) throw std::runtime_error("action groups " + path + ": group " + group + " holds a non-string");
      const auto [it, fresh] = groups_.emplace(normalized(t.get<std::string>()), group);
      if (!fresh && it->second != group)
        throw std::runtime_error("action groups " + path + ": '" + t.get<std::string>() + "' is in " + it->second + " and " + group);
    }
  }
}

std::optional<std::string> ActionGroups::group_of(const std::string& template_label) const {
  const auto it = groups_.find(normalized(template_label));
  if (it == groups_.end()) return std::nullopt;
  return it->second;
}

std::string short_caption(const std::string& t, const std::vector<std::string>& placeholders) {
  std::string out;
  std::size_t slot = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '[') {
      out += t[i];
      continue;
    }
    const auto close = t.find(']', i);
    if (close == std::string::npos) throw std::invalid_argument("template '" + t + "' has an unclosed [");
    if (slot >= placeholders.size())
      throw std::invalid_argument("template '" + t + "' has more slots than the " + std::to_string(placeholders.size()) + " placeholders");
    out += placeholders[slot++];
    i = close;
  }
  if (slot != placeholders.size())
    throw std::invalid_argument("template '" + t + "' has " + std::to_string(slot) + " slots for " + std::to_string(placeholders.size()) + " placeholders");
  return out;
}

}  // namespace freehoi
