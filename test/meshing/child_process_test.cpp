// The one codec of the mesher child processes, and the face-label spread of the CGAL meshes.

#include "meshing/child_process.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>

#include "meshing/face_labels.hpp"

namespace sbrm {
namespace {

using ::testing::HasSubstr;

TetMesh two_tets() {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tet_region = {0, 1};
  m.faces = {{1, 2, 3}, {0, 1, 2}};
  m.face_surface = {2, 0};
  m.point_well = {kNone, kNone, kNone, 0, 1};
  return m;
}

TEST(ChildProcess, AMeshCrossesThePipeUnchanged) {
  const TetMesh sent = two_tets();
  const std::vector<std::int64_t> counts = {7, -1, std::int64_t{1} << 40};
  const ChildRun run = run_in_child([&](PipeWriter& w) { send_mesh(w, sent, counts); }, 30, "test");
  ASSERT_EQ(run.signal, 0);
  ASSERT_FALSE(run.timed_out);
  const MesherReply r = decode_reply(run.message);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.mesh.points, sent.points);
  EXPECT_EQ(r.mesh.tets, sent.tets);
  EXPECT_EQ(r.mesh.tet_region, sent.tet_region);
  EXPECT_EQ(r.mesh.faces, sent.faces);
  EXPECT_EQ(r.mesh.face_surface, sent.face_surface);
  EXPECT_EQ(r.mesh.point_well, sent.point_well);
  EXPECT_EQ(r.counts, counts);
}

TEST(ChildProcess, AFailureCarriesItsKindCodeAndMessage) {
  const ChildRun run = run_in_child(
      [](PipeWriter& w) { send_failure(w, FailureKind::MesherTimeLimit, 10, "an input error"); }, 30, "test");
  const MesherReply r = decode_reply(run.message);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.kind, FailureKind::MesherTimeLimit);
  EXPECT_EQ(r.code, 10);
  EXPECT_EQ(r.message, "an input error");
}

TEST(ChildProcess, ACrashIsASignalNotAMessage) {
  const ChildRun run = run_in_child([](PipeWriter&) { std::raise(SIGSEGV); }, 30, "test");
  EXPECT_EQ(run.signal, SIGSEGV);
  EXPECT_TRUE(run.message.empty());
}

// This process's address space now (VmSize), in bytes.
std::size_t address_space_now() {
  std::ifstream in("/proc/self/status");
  std::string key;
  std::size_t kb = 0;
  while (in >> key)
    if (key == "VmSize:") {
      in >> kb;
      break;
    }
  return kb * 1024;
}

// Under a memory limit, a crash counts as out of memory only with evidence. The child crashes with
// errno not ENOMEM (what the flaky batch.memory_limit run saw), once after allocations failed at
// the limit and once with most of the limit free: the first is the guard's out-of-memory frame,
// the second keeps its signal.
void crash_under_a_limit(PipeWriter& w, bool exhaust) {
  const std::size_t limit = address_space_now() + (std::size_t{256} << 20);
  rlimit lim{limit, limit};
  if (::setrlimit(RLIMIT_AS, &lim) != 0) return;
  install_out_of_memory_guard(w, encode_failure(FailureKind::OutOfMemory, 1, "out of memory"));
  if (exhaust)
    for (int k = 0; k < 100000; ++k) {
      void* volatile block = std::malloc(std::size_t{1} << 20);  // volatile: not elided
      if (!block) break;
    }
  errno = 0;
  std::raise(SIGSEGV);
}

TEST(ChildProcess, ACrashUnderAMemoryLimitIsOutOfMemoryOnlyWithEvidence) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: RLIMIT_AS cannot apply";
#endif
  const ChildRun exhausted = run_in_child([](PipeWriter& w) { crash_under_a_limit(w, true); }, 30, "test");
  ASSERT_EQ(exhausted.signal, 0);
  const MesherReply r = decode_reply(exhausted.message);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.kind, FailureKind::OutOfMemory);
  const ChildRun healthy = run_in_child([](PipeWriter& w) { crash_under_a_limit(w, false); }, 30, "test");
  EXPECT_EQ(healthy.signal, SIGSEGV);
  EXPECT_TRUE(healthy.message.empty());
  EXPECT_EQ(address_space_margin_bytes(std::size_t{110} << 20), std::size_t{16} << 20);
  EXPECT_EQ(address_space_margin_bytes(std::size_t{4} << 30), std::size_t{256} << 20);
}

TEST(ChildProcess, TruncatedOrPaddedMessagesAreRejected) {
  const ChildRun run = run_in_child([](PipeWriter& w) { send_mesh(w, two_tets()); }, 30, "test");
  ASSERT_GT(run.message.size(), 8u);
  EXPECT_THROW(decode_reply(run.message.substr(0, run.message.size() - 1)), Error);
  EXPECT_THROW(decode_reply(run.message.substr(0, 12)), Error);
  EXPECT_THROW(decode_reply(run.message + "x"), Error);
  std::string bad_frame = run.message;
  bad_frame[0] = 7;
  EXPECT_THROW(decode_reply(bad_frame), Error);
  // A count that claims more than the message holds is refused before anything is allocated.
  std::string huge = run.message;
  const std::int64_t n = std::int64_t{1} << 60;
  huge.replace(4, sizeof n, reinterpret_cast<const char*>(&n), sizeof n);
  EXPECT_THAT([&] { decode_reply(huge); }, ::testing::ThrowsMessage<Error>(HasSubstr("malformed")));
}

TEST(FaceLabels, LabelsSpreadAcrossSharedEdgesOfTheSameInterfaceOnly) {
  // A strip of four faces along x: 0-1 and 1-2 share edges, 2-3 shares one too, but face 3 lies
  // between other subdomains. Face 4 shares no edge with any labelled face.
  const std::vector<std::array<std::int64_t, 3>> faces = {
      {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4, 5}, {10, 11, 12}};
  const std::vector<std::array<int, 2>> sides = {{0, 1}, {0, 1}, {0, 1}, {1, 2}, {0, 1}};
  std::vector<int> labels = {5, kUnlabelled, kUnlabelled, kUnlabelled, kUnlabelled};
  const FaceLabelSpread s = spread_face_labels(faces, sides, labels);
  EXPECT_EQ(labels, (std::vector<int>{5, 5, 5, kUnlabelled, kUnlabelled}));
  EXPECT_EQ(s.labelled_by_neighbours, 2);
  EXPECT_EQ(s.unlabelled, 2);
}

TEST(FaceLabels, GivenLabelsAreKeptAndTheOrderDoesNotMatter) {
  const std::vector<std::array<std::int64_t, 3>> faces = {{0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4, 5}};
  const std::vector<std::array<int, 2>> sides(4, {0, 1});
  std::vector<int> a = {kUnlabelled, 3, kUnlabelled, kUnlabelled};
  spread_face_labels(faces, sides, a);
  EXPECT_EQ(a, (std::vector<int>{3, 3, 3, 3}));
  std::vector<std::array<std::int64_t, 3>> rev(faces.rbegin(), faces.rend());
  std::vector<int> b = {kUnlabelled, kUnlabelled, 3, kUnlabelled};
  spread_face_labels(rev, sides, b);
  EXPECT_EQ(b, (std::vector<int>{3, 3, 3, 3}));
  std::vector<int> wrong_size = {1};
  EXPECT_THROW(spread_face_labels(faces, sides, wrong_size), InvalidInput);
}

}  // namespace
}  // namespace sbrm
