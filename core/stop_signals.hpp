#pragma once
/// \file stop_signals.hpp
/// SIGINT, SIGTERM and SIGHUP in the command-line program, and its children.
///
/// install_stop_signals() (first thing in main, before any thread starts: the threads inherit its
/// mask) blocks the stop signals and starts a thread that waits for them, so that their handling
/// runs as ordinary code, not in a signal handler. On a stop signal: the hook, when one is set
/// (the batch driver: stop scheduling, kill the workers, report the batch as interrupted);
/// otherwise the staging folders of the process are removed (core/io/output_dir.hpp), a line says
/// so on stderr, and the process ends by that signal. A second signal while a hook runs ends the
/// process the same way. Forked children (the mesher's, the batch's workers) die with the process:
/// they set PR_SET_PDEATHSIG (reset_stop_signals_in_child), so none outlives a SIGKILL either.
///
/// SIGXFSZ is ignored: a file-size limit (ulimit -f) makes a write fail with EFBIG, reported as an
/// error naming the file, instead of killing the process in silence.

namespace sbrm {

void install_stop_signals();
/// The action on the first stop signal instead of ending the process (called from the signal
/// thread with the signal's number; nullptr: the default).
void set_stop_hook(void (*hook)(int signal));
/// In a forked child, before its work or exec (async-signal-safe): the stop signals unblocked and
/// at their default action, and SIGKILL when the forking thread's process ends. Returns false
/// when the parent is already gone (the child should _exit at once).
bool reset_stop_signals_in_child(int parent_pid) noexcept;

}  // namespace sbrm
