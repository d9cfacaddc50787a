// The data directory freehoi reads its tables and open data from (systems/data/data_dir.hpp).
#pragma once

#include "systems/data/data_dir.hpp"
