// The flags of construct's and reconstruct's stages, shared by build-dataset.
#pragma once

namespace CLI {
class App;
}

namespace freehoi {

struct ConstructStages;
struct ReconstructStages;

void add_construct_flags(CLI::App& cmd, ConstructStages& stages);
void add_reconstruct_flags(CLI::App& cmd, ReconstructStages& stages);

}  // namespace freehoi
