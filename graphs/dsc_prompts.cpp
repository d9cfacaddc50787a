#include "graphs/dsc_prompts.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/caption/dsc.hpp"
#include "systems/render/previews.hpp"

namespace freehoi {
namespace {

void write_file(const std::filesystem::path& path, const void* data, std::size_t size) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!f.flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

DscPromptsResult write_dsc_prompts(const std::string& store_dir, const std::string& out_dir) {
  StoreReader reader(store_dir, component_catalog());
  const std::filesystem::path out(out_dir);
  std::filesystem::create_directories(out / "answers");
  std::ofstream lines(out / "prompts.jsonl");
  DscPromptsResult r;
  for (EntityId id : reader.ids()) {
    EntityRecord e(id);
    reader.read(id, e);
    const ClipMeta* meta = e.find<ClipMeta>();
    const PartContacts* contacts = e.find<PartContacts>();
    if (e.find<Failure>() || !meta || !contacts) {
      ++r.skipped;
      continue;
    }
    const std::filesystem::path dir = out / meta->video_id;
    std::filesystem::create_directories(dir);
    const std::string prompt = dsc_prompt(*contacts, *meta);
    write_file(dir / "prompt.txt", prompt.data(), prompt.size());
    nlohmann::json images = nlohmann::json::array();
    if (const FramePair* pair = e.find<FramePair>(); pair && !pair->hoi_png.empty()) {
      write_file(dir / "hoi.png", pair->hoi_png.data(), pair->hoi_png.size());
      images.push_back((dir / "hoi.png").string());
    }
    if (e.find<ObjectMesh>() && e.find<HandVertices>()) {
      write_png((dir / "render.png").string(), render_entity(e, 320));
      images.push_back((dir / "render.png").string());
    }
    lines << nlohmann::json{{"video_id", meta->video_id},
                            {"prompt", prompt},
                            {"images", images},
                            {"answer", (out / "answers" / (meta->video_id + ".json")).string()}}
                 .dump()
          << "\n";
    ++r.written;
  }
  if (!lines.flush()) throw std::runtime_error("cannot write " + (out / "prompts.jsonl").string());
  return r;
}

}  // namespace freehoi
