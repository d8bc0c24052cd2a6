#pragma once

// The run's cancellation token: SIGINT (Ctrl-C) and SIGTERM ask every stage
// to stop. Long loops call throw_if_cancelled(); the render driver polls fd().
// A stage that does not reach a check within kGrace (a long library call) is
// stopped by a backstop: it kills the engine processes, runs the cleanups the
// stages registered (the last good output is put back, half-written files go)
// and ends the process with exit 130, so that a stop never takes more than
// about a second and never leaves half a run behind.
#include <functional>
#include <mutex>
#include <string_view>

namespace sherd::cancel {

//! Installs the handlers (once per process; the CLI's stage commands call it).
//! SIGINT that the process started with ignored (`sherd ... &` in a
//! non-interactive shell: the shell ignores it for background jobs so that a
//! Ctrl-C at the terminal does not reach them) stays ignored; SIGTERM always
//! cancels.
void install();
//! True once install() has run.
bool installed();
//! True once SIGINT or SIGTERM has arrived (or request() was called).
bool requested();
//! Cancels as a signal would (tests; a stage that must give up).
void request();
//! Throws Interrupted("WHERE: interrupted ...") when the run is cancelled.
void throw_if_cancelled(std::string_view where);
//! A file descriptor that becomes readable, and stays so, once the run is
//! cancelled (-1 before install()).
int fd();
//! The run is unwinding after a cancel (an Interrupted was thrown): the
//! backstop then waits longer before it ends the process.
void acknowledge();

//! Held while a file is created in or renamed into the output folder; the
//! backstop holds it until the process ends, so that nothing lands after its
//! cleanup.
std::mutex& file_mutex();

//! The backstop's cleanups, in this order.
enum class Step { KillChildren = 0, PutBack = 1, RemoveTemporaries = 2 };
//! Registers fn (run with file_mutex() held) until the returned id is removed.
int on_backstop(Step step, std::function<void()> fn);
void remove_backstop(int id);

}  // namespace sherd::cancel
