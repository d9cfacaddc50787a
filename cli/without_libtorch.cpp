// freehoi: the command line without libtorch (cli/libtorch_process.hpp). main runs train and
// generate, and rerun runs a store they wrote, in freehoi-touch, so the two entry points into
// TOUCH that their commands call are never reached here. They are defined to say so, instead
// of linking libtorch for them.
#include <stdexcept>

#include "cli/libtorch_process.hpp"
#include "graphs/generate.hpp"
#include "graphs/train.hpp"

namespace freehoi {

bool has_libtorch() { return false; }

namespace {

[[noreturn]] void not_here(const char* what) {
  throw std::logic_error(std::string(what) +
                         " reached in freehoi, which links no libtorch: it runs in "
                         "freehoi-touch (cli/libtorch_process.hpp)");
}

}  // namespace

TouchTrainResult train_touch(const TouchTrainOptions&) { not_here("train_touch"); }

GenerateResult generate_store(const GenerateOptions&) { not_here("generate_store"); }

}  // namespace freehoi
