#pragma once
/// \file driver.hpp
/// sbrm batch MANIFEST -o OUT [-j N] [--task I | --gather | --emit-slurm]: many runs, each in its
/// own worker process with a wall-time and a memory limit, resumable (runs are identified by a
/// content hash; OUT/runs/ID/ appears complete, result.json last, or not at all), summarised in
/// OUT/summary.csv and OUT/summary.json; the same manifest as a Slurm job array.

#include <CLI/CLI.hpp>
#include <string>

namespace sbrm::app {

class BatchCommand {
 public:
  /// Registers the `batch` subcommand and its options on `app`.
  explicit BatchCommand(CLI::App& app);
  /// True when the command line chose `batch`.
  bool chosen() const { return cmd_->parsed(); }
  /// Runs it; returns the exit code (0: every run has a result, whatever its status; 1: invalid
  /// manifest; 2: runs are missing or the driver failed; 130: interrupted).
  int run() const;

 private:
  CLI::App* cmd_;
  std::string manifest_, out_;
  int jobs_ = 1;
  int task_ = -1;
  bool gather_ = false, emit_slurm_ = false;
};

}  // namespace sbrm::app
