#include "apps/cli/failure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <new>
#include <system_error>

#include "apps/stages/pipeline.hpp"
#include "core/io/output_dir.hpp"
#include "core/io/yaml_reader.hpp"

namespace sbrm::app {

namespace {

namespace fs = std::filesystem;

std::string written_note(const std::string& out_dir) {
  const std::string aside = results_aside_folder(out_dir);
  return fmt::format(
      "no results were written; {}/report.json holds the error{}", out_dir,
      aside.empty() ? "" : fmt::format("; the earlier run's results were moved to {}/{}/", out_dir, aside));
}

}  // namespace

nlohmann::ordered_json move_earlier_results_aside(const std::string& out_dir) {
  const MovedAside moved = move_results_aside(out_dir);
  if (moved.folder.empty()) return nullptr;
  return {{"folder", moved.folder}, {"files", moved.files}};
}

nlohmann::ordered_json failure_json(const Failure& f) {
  return {{"kind", to_string(f.kind)}, {"code", f.code}, {"signal", f.signal}, {"message", f.message}};
}

nlohmann::ordered_json problems_json(const InvalidInput& e) { return problems_json(e.diagnostics()); }

nlohmann::ordered_json problems_json(const std::vector<Diagnostic>& diags) {
  nlohmann::ordered_json d = nlohmann::ordered_json::array();
  for (const auto& p : diags)
    d.push_back({{"file", p.where.file},
                 {"line", p.where.line},
                 {"column", p.where.column},
                 {"object", p.object},
                 {"message", p.message}});
  return d;
}

Failure failure_of(const std::exception_ptr& ep) {
  Failure f;
  try {
    std::rethrow_exception(ep);
  } catch (const InvalidInput& e) {
    f.kind = FailureKind::InvalidInput;
    f.exit_code = 1;
    f.message = e.diagnostics().empty() ? e.what() : e.diagnostics().front().str();
    f.details["model_problems"] = problems_json(e);
  } catch (const MeshingFailed& e) {
    f.kind = e.kind();
    f.code = e.code() != 0 ? std::to_string(e.code()) : "";
    f.signal = e.signal();
    f.message = e.what();
    f.exit_code = 3;
  } catch (const OutputError& e) {
    f.kind = FailureKind::Output;
    f.message = e.what();
  } catch (const NotConverged& e) {
    f.kind = FailureKind::NotConverged;
    f.message = e.what();
    f.exit_code = 4;
  } catch (const std::bad_alloc& e) {
    f.kind = FailureKind::OutOfMemory;
    f.message = fmt::format("out of memory ({})", e.what());
  } catch (const std::system_error& e) {
    // A thread that cannot start under a memory limit: EAGAIN from pthread_create.
    f.kind = e.code() == std::errc::resource_unavailable_try_again ? FailureKind::OutOfMemory
                                                                   : FailureKind::Internal;
    f.message = e.what();
  } catch (const std::exception& e) {
    f.kind = FailureKind::Internal;
    f.message = e.what();
  } catch (...) {
    f.kind = FailureKind::Internal;
    f.message = "unknown failure";
  }
  return f;
}

void write_failure_report(const std::string& out_dir, const std::string& command, const std::string& input,
                          const Failure& f) {
  if (out_dir.empty()) return;
  try {
    nlohmann::ordered_json r;
    r["sbrm_version"] = SBRM_VERSION;
    r["command"] = command;
    r["model"] = {{"file", input}};
    r["ok"] = false;
    r["error"] = failure_json(f);
    for (const auto& [k, v] : f.details.items()) r[k] = v;
    std::filesystem::create_directories(out_dir);
    if (auto moved = move_earlier_results_aside(out_dir); !moved.is_null()) r["previous_results"] = moved;
    OutputDir out(out_dir);
    write_text_file(out.file("report.json"), r.dump(2) + "\n");
    out.commit();
  } catch (const std::exception& e) {
    // Nothing that looks like success may stay: an earlier successful report of ours goes.
    withdraw_success_report(out_dir);
    std::cerr << fmt::format("error: {}: cannot write the failure report: {}\n", out_dir, e.what());
  }
}

int fail(const std::string& command, const std::string& input, const std::string& out_dir, const Failure& f) {
  write_failure_report(out_dir, command, input, f);
  return f.exit_code;
}

int fail_plc_check(const Model& m, const SurfaceStages& st, const std::string& command,
                   const std::string& out_dir) {
  report_plc_problems(m, st, command.c_str(),
                      out_dir.empty() ? "nothing was written" : written_note(out_dir));
  Failure f = plc_check_failure(m, st);
  f.details["valid_model"] = true;
  f.details["plc"] = plc_json(st);
  f.details["geometry"] = geometry_json(st);
  return fail(command, m.file, out_dir, f);
}

Failure plc_check_failure(const Model& m, const SurfaceStages& st) {
  Failure f;
  f.kind = FailureKind::PlcCheck;
  f.exit_code = 1;
  std::vector<std::string> kinds;
  for (const auto& p : st.check.problems)
    if (std::find(kinds.begin(), kinds.end(), std::string(to_string(p.kind))) == kinds.end())
      kinds.push_back(std::string(to_string(p.kind)));
  std::sort(kinds.begin(), kinds.end());
  for (const auto& k : kinds) f.code += (f.code.empty() ? "" : "+") + k;
  // The first problem (the root cause: geometric problems come first), located in the model file.
  if (st.check.problems.empty()) {
    f.message = m.file + ": the PLC fails its check";
  } else {
    const PlcProblem& p = st.check.problems.front();
    const auto [where, near] = plc_problem_location(m, st, p);
    f.message = Diagnostic{where, "PLC check (" + to_string(p.kind) + ")", p.message + near}.str();
  }
  return f;
}

int run_command(const std::string& command, const std::string& input, const std::string& out_dir,
                const std::function<int()>& body) {
  try {
    return body();
  } catch (...) {
    const std::exception_ptr ep = std::current_exception();
    const Failure f = failure_of(ep);
    const std::string written = out_dir.empty() ? "nothing was written" : written_note(out_dir);
    try {
      std::rethrow_exception(ep);
    } catch (const InvalidInput& e) {
      report_invalid(e, input, command.c_str(), written);
    } catch (...) {
      const char* what = f.kind == FailureKind::NotConverged  ? "the simulation did not converge"
                         : f.kind == FailureKind::Output      ? "cannot write the results"
                         : f.exit_code == 3                   ? "meshing failed"
                         : f.kind == FailureKind::OutOfMemory ? "out of memory"
                                                              : "failed";
      std::cerr << "error: " << input << ": " << what << ": " << f.message << "\n";
      std::cerr << fmt::format("sbrm {}: {}\n", command, written);
    }
    return fail(command, input, out_dir, f);
  }
}

}  // namespace sbrm::app
