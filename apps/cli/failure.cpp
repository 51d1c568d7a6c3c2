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

// The results of the earlier successful run in out_dir: the files its report.json lists, and the
// names sbrm writes that a report does not list (a simulation's snapshots, compare's files).
std::vector<std::string> earlier_results(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  const fs::path report = dir / "report.json";
  if (!fs::is_regular_file(report, ec)) return names;
  try {
    const auto j = nlohmann::json::parse(read_text_file(report.string()).value_or("{}"));
    if (!j.is_object() || j.value("ok", false) != true) return names;  // a failure report: nothing to keep
    if (j.contains("files") && j["files"].is_array())
      for (const auto& f : j["files"])
        if (f.is_string() && fs::path(f.get<std::string>()).filename() == f.get<std::string>())
          names.push_back(f.get<std::string>());
  } catch (const std::exception&) {
    return names;  // not a report of ours: leave the folder alone
  }
  static const char* known[] = {"curves.vtu",
                                "patches.vtu",
                                "surface.vtu",
                                "model.poly",
                                "mesh.vtu",
                                "mesh.msh",
                                "mesh.node",
                                "mesh.ele",
                                "mesh.face",
                                "quality.csv",
                                "quality.svg",
                                "surfaces.svg",
                                "section.svg",
                                "saturation.svg",
                                "index.html",
                                "wells.csv",
                                "solution.pvd",
                                "profile.csv",
                                "profile.svg",
                                "production.csv",
                                "production.svg",
                                "compare.md",
                                "compare.json",
                                "compare.svg",
                                "section_tetgen.svg",
                                "section_tetgen_improved.svg",
                                "section_cgal.svg",
                                "tetgen.vtu",
                                "cgal.vtu",
                                "surface_parametric.vtu",
                                "surface_distance.vtu",
                                "aspect_ratio.csv",
                                "aspect_ratio.json",
                                "aspect_ratio.svg"};
  for (const char* k : known) names.emplace_back(k);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("solution_", 0) == 0 && e.path().extension() == ".vtu") names.push_back(n);
  }
  names.push_back("report.json");
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string written_note(const std::string& out_dir) {
  const bool earlier = !earlier_results(out_dir).empty();
  return fmt::format("no results were written; {}/report.json holds the error{}", out_dir,
                     earlier ? fmt::format("; the earlier run's results were moved to {}/{}/", out_dir,
                                           kPreviousResultsFolder)
                             : "");
}

}  // namespace

nlohmann::ordered_json move_earlier_results_aside(const std::string& out_dir) {
  nlohmann::ordered_json moved = nlohmann::ordered_json::array();
  const fs::path dir(out_dir);
  const std::vector<std::string> names = earlier_results(dir);
  if (names.empty()) return moved;
  const fs::path prev = dir / kPreviousResultsFolder;
  std::error_code ec;
  fs::remove_all(prev, ec);
  fs::create_directories(prev, ec);
  if (ec) throw Error("cannot create '" + prev.string() + "' for the earlier results: " + ec.message());
  // report.json last: until it moves, the folder still says which run its files belong to.
  for (const auto& n : names) {
    if (n == "report.json" || !fs::exists(dir / n, ec)) continue;
    fs::rename(dir / n, prev / n, ec);
    if (ec) throw Error("cannot move '" + (dir / n).string() + "' aside: " + ec.message());
    moved.push_back(n);
  }
  fs::rename(dir / "report.json", prev / "report.json", ec);
  if (ec) throw Error("cannot move '" + (dir / "report.json").string() + "' aside: " + ec.message());
  moved.push_back("report.json");
  return moved;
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
    if (auto moved = move_earlier_results_aside(out_dir); !moved.empty())
      r["previous_results"] = {{"folder", kPreviousResultsFolder}, {"files", moved}};
    OutputDir out(out_dir);
    write_text_file(out.file("report.json"), r.dump(2) + "\n");
    out.commit();
  } catch (const std::exception& e) {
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
