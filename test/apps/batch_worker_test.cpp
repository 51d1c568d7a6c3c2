// The batch's worker processes and the classification of their ends, on real processes (a shell
// that kills itself, a process tree that outlives the limit) rather than on made-up statuses.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include "apps/batch/manifest.hpp"
#include "apps/batch/worker.hpp"

namespace fs = std::filesystem;
using namespace sbrm::app::batch;
using ::testing::HasSubstr;

namespace {

struct Sandbox {
  fs::path dir;
  Sandbox() {
    dir = fs::temp_directory_path() / ("sbrm_batch_worker_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Sandbox() { fs::remove_all(dir); }
  ProcessResult sh(const std::string& script, ProcessLimits l = {}) {
    return run_process("/bin/sh", {"-c", script}, dir, dir / "out.txt", dir / "err.txt", l);
  }
  std::string err() const {
    std::ifstream in(dir / "err.txt");
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

}  // namespace

TEST(BatchWorker, CrashIsClassifiedWithTheSignalName) {
  Sandbox s;
  for (const auto& [sig, name] : {std::pair{"SEGV", "SIGSEGV"}, std::pair{"ABRT", "SIGABRT"}}) {
    const ProcessResult p = s.sh(std::string("kill -") + sig + " $$");
    ASSERT_TRUE(p.started) << p.start_error;
    EXPECT_FALSE(p.exited);
    const Outcome o = classify_stage("mesh", p, s.err(), nullptr, 10, 0);
    EXPECT_EQ(o.status, RunStatus::Crashed);
    EXPECT_EQ(o.code, name);
    EXPECT_THAT(o.message, HasSubstr(name));
  }
}

TEST(BatchWorker, TimeLimitKillsTheWholeProcessGroup) {
  Sandbox s;
  const auto t0 = std::chrono::steady_clock::now();
  // A grandchild that would sleep for a minute: killed with its parent at the limit.
  const ProcessResult p = s.sh("sleep 60 & echo $! > grandchild.pid; wait", {.time_s = 0.5});
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(p.timed_out);
  EXPECT_LT(took, 10.0);
  EXPECT_EQ(classify_stage("simulate", p, s.err(), nullptr, 0.5, 0).status, RunStatus::Timeout);
  std::ifstream in(s.dir / "grandchild.pid");
  pid_t g = 0;
  ASSERT_TRUE(in >> g);
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    std::ifstream stat("/proc/" + std::to_string(g) + "/stat");
    std::string pid, comm, state;
    gone = !(stat >> pid >> comm >> state) || state == "Z";
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone) << "the grandchild " << g << " survived the time limit";
}

// A stage's failure is classified by the error its report.json carries (kind, code, signal,
// message), never by the text on its stderr: a stderr that says something else changes nothing.
TEST(BatchWorker, FailuresAreClassifiedByTheReportsError) {
  Sandbox s;
  ProcessResult p = s.sh("echo 'error: the PLC fails its check (open_edge)' >&2; exit 3");
  auto report = [](const char* kind, const char* code, int signal, const char* message) {
    return nlohmann::json{
        {"ok", false}, {"error", {{"kind", kind}, {"code", code}, {"signal", signal}, {"message", message}}}};
  };
  Outcome o = classify_stage("mesh", p, s.err(), report("mesher", "3", 0, "TetGen failed"), 10, 0);
  EXPECT_EQ(o.status, RunStatus::MesherError);
  EXPECT_EQ(o.code, "3");
  EXPECT_THAT(o.meaning, HasSubstr("self-intersection"));
  EXPECT_EQ(o.message, "TetGen failed");
  o = classify_stage("mesh", p, s.err(), report("mesher", "", 11, "TetGen stopped"), 10, 0);
  EXPECT_EQ(o.status, RunStatus::MesherError);
  EXPECT_EQ(o.code, "SIGSEGV");
  o = classify_stage("mesh", p, s.err(), report("mesher_time_limit", "", 0, "late"), 10, 0);
  EXPECT_EQ(o.status, RunStatus::MesherError);
  EXPECT_EQ(o.code, "time_limit");
  o = classify_stage("mesh", p, s.err(), report("bad_mesh", "", 0, "no region"), 10, 0);
  EXPECT_EQ(o.status, RunStatus::MesherError);
  EXPECT_EQ(o.code, "bad_mesh");
  o = classify_stage("mesh", p, s.err(), report("out_of_memory", "1", 0, "out of memory"), 10, 100);
  EXPECT_EQ(o.status, RunStatus::OutOfMemory);
  EXPECT_EQ(o.code, "mesher");  // exit 3: the mesher's allocation
  p = s.sh("exit 2");
  o = classify_stage("mesh", p, s.err(), report("out_of_memory", "", 0, "out of memory"), 10, 100);
  EXPECT_EQ(o.status, RunStatus::OutOfMemory);
  EXPECT_EQ(o.code, "");
  // A bug of sbrm (an internal check failed) has a status of its own, never a bad model's.
  o = classify_stage("mesh", p, s.err(), report("internal", "", 0, "x"), 10, 0);
  EXPECT_EQ(o.status, RunStatus::Internal);
  EXPECT_EQ(std::string(to_string(o.status)), "internal_error");
  EXPECT_THAT(o.meaning, HasSubstr("a bug of sbrm"));
  o = classify_stage("mesh", p, s.err(), report("output", "", 0, "cannot write 'x': No space left on device"),
                     10, 0);
  EXPECT_EQ(o.status, RunStatus::Failed);
  EXPECT_EQ(o.code, "output");
  p = s.sh("exit 4");
  EXPECT_EQ(classify_stage("simulate", p, "", report("not_converged", "", 0, "CG"), 10, 0).status,
            RunStatus::NotConverged);
  // Invalid model: the first located problem, and how many more.
  p = s.sh("exit 1");
  nlohmann::json invalid = report("invalid_input", "", 0, "model.yaml:3:5: curve 'a': bad");
  invalid["model_problems"] = {
      {{"file", "model.yaml"}, {"line", 3}, {"column", 5}, {"object", "curve 'a'"}, {"message", "bad"}},
      {{"file", "model.yaml"}, {"line", 9}, {"column", 1}, {"object", "curve 'b'"}, {"message", "worse"}}};
  o = classify_stage("check", p, "", invalid, 10, 0);
  EXPECT_EQ(o.status, RunStatus::InvalidModel);
  EXPECT_EQ(o.message, "model.yaml:3:5: curve 'a': bad (and 1 more problem)");
  o = classify_stage("mesh", p, "", report("plc_check", "open_edge+two_seeds", 0, "gap"), 10, 0);
  EXPECT_EQ(o.status, RunStatus::PlcCheckFailed);
  EXPECT_EQ(o.code, "open_edge+two_seeds");
  EXPECT_EQ(o.message, "gap");
  // The quality stage reads a mesh file: any failure of it is an unreadable file.
  EXPECT_EQ(classify_stage("quality", p, "", invalid, 10, 0).status, RunStatus::Failed);
}

TEST(BatchWorker, WithoutAReportTheProcessDecides) {
  Sandbox s;
  // The text on stderr is only quoted: "bad_alloc" there no longer makes an out-of-memory status.
  ProcessResult p = s.sh("echo 'error: std::bad_alloc' >&2; exit 2");
  Outcome o = classify_stage("mesh", p, s.err(), nullptr, 10, 100);
  EXPECT_EQ(o.status, RunStatus::Failed);
  EXPECT_EQ(o.message, "std::bad_alloc");
  p = s.sh("exit 3");
  EXPECT_EQ(classify_stage("mesh", p, s.err(), nullptr, 10, 0).status, RunStatus::MesherError);
  p = s.sh("exit 4");
  EXPECT_EQ(classify_stage("simulate", p, s.err(), nullptr, 10, 0).status, RunStatus::NotConverged);
  p = s.sh("exit 1");
  EXPECT_EQ(classify_stage("check", p, s.err(), nullptr, 10, 0).status, RunStatus::InvalidModel);
  p = s.sh("kill -SEGV $$");
  o = classify_stage("mesh", p, s.err(), nullptr, 10, 0);
  EXPECT_EQ(o.status, RunStatus::Crashed);
  EXPECT_EQ(o.code, "SIGSEGV");
  // A sanitizer's report ends the process with kSanitizerExitCode, whatever its report says.
  p = s.sh("echo '==1==ERROR: AddressSanitizer: heap-use-after-free' >&2; exit 86");
  o = classify_stage("mesh", p, s.err(), nlohmann::json{{"ok", true}}, 10, 0);
  EXPECT_EQ(o.status, RunStatus::Crashed);
  EXPECT_EQ(o.code, "sanitizer");
}

TEST(BatchWorker, ProgramThatCannotStart) {
  Sandbox s;
  const ProcessResult p = run_process("/no/such/program", {}, s.dir, s.dir / "o", s.dir / "e", {});
  EXPECT_FALSE(p.started);
  EXPECT_THAT(p.start_error, HasSubstr("No such file"));
  EXPECT_EQ(classify_stage("check", p, "", nullptr, 10, 0).status, RunStatus::Failed);
}

TEST(BatchWorker, RunStatusesSpellAndParseBack) {
  std::set<std::string> spelled;
  for (RunStatus s : kAllRunStatuses) {
    EXPECT_EQ(parse_run_status(to_string(s)), s);
    spelled.insert(to_string(s));
  }
  EXPECT_EQ(spelled.size(), std::size(kAllRunStatuses));  // no two statuses spelled alike
  EXPECT_EQ(std::string(to_string(RunStatus::PlcCheckFailed)), "plc_check_failed");
  EXPECT_FALSE(parse_run_status("OK").has_value());
}

TEST(BatchManifest, Fnv1a64KnownValues) {
  // Reference values of FNV-1a 64 (the algorithm's published test vectors).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}
