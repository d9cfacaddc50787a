// Cooperative cancellation: SIGINT (and SIGTERM) set a flag that sources and batch loops poll.
// A streaming run then stops taking new entities, finishes those in flight, flushes and closes
// its store, and the command exits with status 130.
#pragma once

#include <atomic>

namespace freehoi {

// Installs handlers for SIGINT and SIGTERM that only set the flag (async-signal-safe).
void install_interrupt_handlers();
bool interrupted();
void request_interrupt();  // what the handler does; tests call it directly
void clear_interrupt();

}  // namespace freehoi
