// `freehoi slurm-script`: sbatch scripts for a run in N parts (systems/scale/slurm_script.hpp).
#pragma once

#include "systems/scale/slurm_script.hpp"

namespace freehoi {

// As write_slurm_scripts; a `freehoi` of "" or "freehoi" becomes this binary's own path.
SlurmScripts slurm_scripts(SlurmScriptOptions options);

}  // namespace freehoi
