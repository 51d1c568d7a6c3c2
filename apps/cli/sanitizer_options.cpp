// Linked into sbrm only in sanitizer builds (SBRM_SANITIZE, the asan preset): a sanitizer that
// reports a bug ends the process with exit code 86 (apps/batch/worker.hpp kSanitizerExitCode), so
// that sbrm batch classifies the run as crashed: sanitizer from its exit code, not from its output.
// Options given in ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS are added to these.

extern "C" {
const char* __asan_default_options() { return "exitcode=86"; }
const char* __ubsan_default_options() { return "exitcode=86"; }
const char* __lsan_default_options() { return "exitcode=86"; }
}
