// freehoi-touch: the command line linked with TOUCH on libtorch (cli/libtorch_process.hpp).
#include "cli/libtorch_process.hpp"

namespace freehoi {

bool has_libtorch() { return true; }

}  // namespace freehoi
