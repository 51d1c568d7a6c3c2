// The batch's worker processes and the classification of their ends, on real processes (a shell
// that kills itself, a process tree that outlives the limit) rather than on made-up statuses.

#include "apps/batch_worker.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "apps/batch_manifest.hpp"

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
    EXPECT_EQ(o.status, status::kCrashed);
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
  EXPECT_EQ(classify_stage("simulate", p, s.err(), nullptr, 0.5, 0).status, status::kTimeout);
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

TEST(BatchWorker, ExitCodesAndMessages) {
  Sandbox s;
  ProcessResult p =
      s.sh("echo 'error: model.yaml: meshing failed: TetGen failed with -pq: x (code 3)' >&2; exit 3");
  Outcome o = classify_stage("mesh", p, s.err(), nullptr, 10, 0);
  EXPECT_EQ(o.status, status::kMesherError);
  EXPECT_EQ(o.code, "3");
  EXPECT_THAT(o.meaning, HasSubstr("self-intersection"));
  EXPECT_THAT(o.message, HasSubstr("meshing failed"));

  p = s.sh("echo 'error: std::bad_alloc' >&2; exit 2");
  EXPECT_EQ(classify_stage("mesh", p, s.err(), nullptr, 10, 100).status, status::kOutOfMemory);
  p = s.sh("echo 'error: something else' >&2; exit 2");
  EXPECT_EQ(classify_stage("mesh", p, s.err(), nullptr, 10, 100).status, status::kFailed);
  p = s.sh("exit 4");
  EXPECT_EQ(classify_stage("simulate", p, s.err(), nullptr, 10, 0).status, status::kNotConverged);
  // Exit 1 of the check: its report says which kind of invalid input.
  p = s.sh("exit 1");
  const nlohmann::json invalid = {
      {"valid_model", false},
      {"model_problems",
       {{{"file", "model.yaml"}, {"line", 3}, {"column", 5}, {"object", "curve 'a'"}, {"message", "bad"}}}}};
  o = classify_stage("check", p, "", invalid, 10, 0);
  EXPECT_EQ(o.status, status::kInvalidModel);
  EXPECT_EQ(o.message, "model.yaml:3:5: curve 'a': bad");
  const nlohmann::json plc = {
      {"valid_model", true},
      {"plc", {{"check", {{"ok", false}, {"problems", {{{"kind", "open_edge"}, {"message", "gap"}}}}}}}}};
  o = classify_stage("check", p, "", plc, 10, 0);
  EXPECT_EQ(o.status, status::kPlcCheckFailed);
  EXPECT_EQ(o.code, "open_edge");
}

TEST(BatchWorker, ProgramThatCannotStart) {
  Sandbox s;
  const ProcessResult p = run_process("/no/such/program", {}, s.dir, s.dir / "o", s.dir / "e", {});
  EXPECT_FALSE(p.started);
  EXPECT_THAT(p.start_error, HasSubstr("No such file"));
  EXPECT_EQ(classify_stage("check", p, "", nullptr, 10, 0).status, status::kFailed);
}

TEST(BatchManifest, Fnv1a64KnownValues) {
  // Reference values of FNV-1a 64 (the algorithm's published test vectors).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}
