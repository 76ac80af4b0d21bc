// Clean interruption of the program's long commands (`run`, `detect`, `track`, the
// emulators): SIGINT and SIGTERM set one flag that the command's loop polls (the runtime
// and the readers take it as a stop callback; library code installs no handler). The
// first signal asks for a clean end (the loop stops after the cycle in progress, and the
// summary is written); the handler is then reset, so a second Ctrl-C ends the program at
// once, the way it would without a handler.
#pragma once

#include <functional>

namespace lookout::tools {

// Installs the handler for SIGINT and SIGTERM (idempotent).
void InstallInterruptHandler();
// True once SIGINT or SIGTERM arrived after InstallInterruptHandler.
bool Interrupted();
// The signal that arrived (SIGINT or SIGTERM), 0 when none.
int InterruptSignal();
// Installs the handler and returns Interrupted as a stop callback.
std::function<bool()> InterruptStop();

}  // namespace lookout::tools
