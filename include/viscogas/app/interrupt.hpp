#pragma once
// Ctrl-C / SIGTERM: the first signal asks the running case to stop at the next step and
// write what it has (marked "interrupted", with a checkpoint for md and hydro runs); a
// second one ends the process at once. Signals within half a second of the first count as
// the same request: timeout(1), for one, sends its signal to the process and to its process
// group, so the process gets it twice at once, and would otherwise die without writing.
// With `announce`, the first request is acknowledged on stderr.
namespace viscogas::app {
void install_interrupt_handlers(bool announce = true);
bool stop_requested();
}  // namespace viscogas::app
