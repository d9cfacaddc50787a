// What a command line needs of the engine besides the graphs: settings structs as JSON
// (engine/settings.hpp), Ctrl-C (engine/cancellation.hpp) and the query language's error
// (engine/query.hpp), which allocator serves the process (engine/process_memory.hpp). The CLI
// includes graphs/ only (cli -> graphs -> systems -> components -> engine); this header is its one
// door to the engine.
#pragma once

#include "engine/cancellation.hpp"
#include "engine/process_memory.hpp"
#include "engine/query.hpp"
#include "engine/run_settings.hpp"
#include "engine/scheduler.hpp"  // run_time_unix_s
#include "engine/settings.hpp"
