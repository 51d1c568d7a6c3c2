// sbrm batch: the driver. Reads the manifest, skips the runs that already have a result, runs the
// others (each stage a worker process: this program itself, /proc/self/exe, with a subcommand),
// classifies how each ended, and writes the summaries; or one run of a Slurm array (--task), the
// summaries alone (--gather), or the sbatch scripts (--emit-slurm).
//
// Sample runs (from the repository root):
//   sbrm batch data/sweeps/paper-perturb.yaml -o out/sweep -j 2      the robustness sweep
//   sbrm batch data/sweeps/paper-perturb.yaml -o out/sweep --emit-slurm
//   sbrm batch data/sweeps/paper-perturb.yaml -o out/sweep --gather

#include "apps/batch/driver.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "apps/batch/manifest.hpp"
#include "apps/batch/summary.hpp"
#include "apps/batch/worker.hpp"
#include "apps/report/run_page.hpp"
#include "apps/stages/pipeline.hpp"
#include "core/io/output_dir.hpp"
#include "core/stop_signals.hpp"

namespace sbrm::app {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using namespace batch;

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_stop_signal(int) { g_cancel.store(true); }

std::string host_name() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) return "host";
  std::string s(h);
  for (char& c : s)
    if (c == '/' || c == ' ') c = '_';
  return s.empty() ? "host" : s;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this program's path (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Removes staging folders left by a driver of this host that is gone (kill -9, a crash, a reboot).
void remove_stale_staging(const fs::path& runs) {
  std::error_code ec;
  const std::string host = host_name();
  for (const auto& e : fs::directory_iterator(runs, ec)) {
    const std::string n = e.path().filename().string();
    if (!n.starts_with(".staging-")) continue;
    const size_t dash = n.rfind('-');
    const size_t host_at = n.find('-', 9);  // after ".staging-ID"
    if (dash == std::string::npos || host_at == std::string::npos || host_at >= dash) continue;
    if (n.substr(host_at + 1, dash - host_at - 1) != host) continue;
    const pid_t pid = static_cast<pid_t>(std::atoi(n.c_str() + dash + 1));
    if (pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM)) continue;  // its driver still runs
    fs::remove_all(e.path(), ec);
  }
}

// A stage's report, or null when the stage wrote none or failed (its report then holds the error).
json successful_report(const fs::path& file) {
  json j = read_json(file);
  return j.is_object() && j.value("ok", true) ? j : json(nullptr);
}

json figures_of(const fs::path& run, const RunSpec& r) {
  json f = json::object();
  const nlohmann::json check = read_json(run / "check" / "report.json");
  if (check.is_object() && check.contains("plc")) f["plc_triangles"] = check["plc"]["triangles"];
  if (!r.meshers.empty()) {
    const nlohmann::json mesh = successful_report(run / ("mesh." + r.meshers[0]) / "report.json");
    if (mesh.is_object()) {
      f["plc_triangles"] = mesh["plc"]["triangles"];
      f["nodes"] = mesh["mesh"]["nodes"];
      f["tets"] = mesh["mesh"]["tets"];
      f["aspect_ratio_max"] = mesh["quality"]["aspect_ratio"]["max"];
      f["fraction_aspect_above_6"] = mesh["quality"]["aspect_ratio"]["fraction_above_6"];
      f["dihedral_min_deg"] = mesh["quality"]["dihedral_deg"]["min"];
      f["dihedral_max_deg"] = mesh["quality"]["dihedral_deg"]["max"];
      f["radius_edge_max"] = mesh["quality"]["radius_edge"]["max"];
      f["volume_rel_error"] = mesh["mesh"]["max_volume_rel_error"];
      f["conformity_ok"] = mesh["conformity"]["ok"];
    }
  }
  const nlohmann::json sim = successful_report(run / "simulate" / "report.json");
  if (sim.is_object()) {
    if (!f.contains("tets")) {
      f["nodes"] = sim["mesh"]["nodes"];
      f["tets"] = sim["mesh"]["tets"];
    }
    if (sim.contains("simulation")) {
      const auto& ss = sim["simulation"];
      f["mass_balance_rel"] = ss["mass_balance_rel"];
      if (ss.contains("production")) {
        f["field_cum_oil_sm3"] = ss["production"].value("field_cum_oil_sm3", nlohmann::json(nullptr));
        f["water_breakthrough_time_s"] = ss["production"]["water_breakthrough_time_s"];
      }
    }
  }
  return f;
}

enum class RunEnd { Done, AlreadyDone, Cancelled };

// Executes one run into OUT/runs/ID: the stages in a staging folder, result.json last, then one
// rename. Returns the result (null when cancelled).
// The mesh stage's verdict on its own mesh (report.json "exactness", meshing/conformity.hpp): for a
// mesher that keeps the PLC (TetGen), a volume or conformity mismatch is a mesher error; CGAL
// Mesh_3 approximates curved surfaces (its figures are in the summary, not a failure).
Outcome exactness_outcome(const fs::path& dir, const RunSpec& r) {
  Outcome outcome;
  if (!r.meshers.empty()) {
    const nlohmann::json mesh = read_json(dir / ("mesh." + r.meshers[0]) / "report.json");
    if (mesh.is_object() && mesh.contains("exactness")) {
      const nlohmann::json& e = mesh["exactness"];
      if (e.value("exact_mesher", false) && !e.value("ok", true)) {
        outcome.status = RunStatus::MesherError;
        outcome.code = e.value("code", "");
        if (outcome.code != "conformity") {
          outcome.meaning =
              "the mesh's region volumes differ from the exact PLC volumes: tets carry the wrong region";
          outcome.message = fmt::format(
              "worst region volume error {:.3g} relative to the exact PLC volumes (region '{}'; healthy "
              "meshes: "
              "about 1e-14; the limit is {:g}); see mesh.{}/report.json, mesh.regions",
              e.value("worst_volume_rel_error", 0.0), e.value("worst_region", ""),
              e.value("region_volume_tolerance", 0.0), r.meshers[0]);
        } else {
          outcome.meaning = "the mesh does not conform to the PLC: its faces do not cover every facet";
          outcome.message =
              fmt::format("conformity failed; see mesh.{}/report.json, conformity.surfaces", r.meshers[0]);
        }
      }
    }
  }
  return outcome;
}

// keep: reports: every stage folder keeps its report.json only.
void keep_reports_only(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> drop;
  for (const auto& sub : fs::directory_iterator(dir, ec))
    if (sub.is_directory() && sub.path().filename() != "logs")
      for (const auto& f : fs::directory_iterator(sub.path(), ec))
        if (f.path().filename() != "report.json") drop.push_back(f.path());
  for (const auto& f : drop) fs::remove_all(f, ec);
}

json result_json(const RunSpec& r, const Outcome& outcome, const json& figures, const json& times,
                 const json& stages, const fs::path& final_dir) {
  json res;
  res["sbrm_version"] = SBRM_VERSION;
  res["id"] = r.id;
  res["status"] = to_string(outcome.status);
  res["code"] = outcome.code;
  res["meaning"] = outcome.meaning;
  res["message"] = outcome.message;
  res["figures"] = figures;
  res["times"] = times;
  res["stages"] = stages;
  res["spec"] = {{"model", r.model},
                 {"label", r.label},
                 {"amplitude_m", r.amplitude ? json(*r.amplitude) : json(nullptr)},
                 {"variant", r.variant ? json(*r.variant) : json(nullptr)},
                 {"mesh_size_m", r.mesh_size ? json(*r.mesh_size) : json(nullptr)},
                 {"generated_model", r.generated},
                 {"stages", r.stages},
                 {"meshers", r.meshers},
                 {"limits", {{"time_s", r.limits.time_s}, {"memory_mb", r.limits.memory_mb}}}};
  res["host"] = host_name();
  if (const char* job = std::getenv("SLURM_ARRAY_JOB_ID"))  // run as a task of a Slurm array
    res["slurm"] = {
        {"array_job_id", job},
        {"array_task_id", std::getenv("SLURM_ARRAY_TASK_ID") ? std::getenv("SLURM_ARRAY_TASK_ID") : ""},
        {"job_id", std::getenv("SLURM_JOB_ID") ? std::getenv("SLURM_JOB_ID") : ""}};
  res["reproduce"] = fmt::format("cd {} && sbrm check model.yaml", final_dir.string());
  return res;
}

json execute_run(const std::string& exe, const RunSpec& r, const fs::path& runs, RunEnd& end) {
  const fs::path final_dir = runs / r.id;
  if (fs::exists(final_dir / "result.json")) {
    end = RunEnd::AlreadyDone;
    return read_json(final_dir / "result.json");
  }
  const fs::path dir = runs / fmt::format(".staging-{}-{}-{}", r.id, host_name(), ::getpid());
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir / "logs", ec);
  if (ec) throw Error(fmt::format("cannot create the run folder '{}': {}", dir.string(), ec.message()));
  write_text_file(dir / "model.yaml", r.model_text);

  const auto t0 = std::chrono::steady_clock::now();
  auto left = [&] {
    return r.limits.time_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Outcome outcome;
  json stages = json::array();
  json times = json::object();
  double tetgen_s = 0;
  bool stop = false;
  for (const StageDef& st : stage_table()) {
    if (stop || std::find(r.stages.begin(), r.stages.end(), st.name) == r.stages.end()) continue;
    const std::vector<std::string> meshers =
        st.per_mesher ? r.meshers : std::vector<std::string>{r.meshers.front()};
    for (const std::string& mesher : meshers) {
      const std::string folder = stage_folder(st, mesher);
      ProcessResult p;
      if (left() <= 0) {
        p.started = true;
        p.timed_out = true;
      } else {
        p = run_process(exe, st.args(mesher), dir, dir / "logs" / (folder + ".out"),
                        dir / "logs" / (folder + ".err"), {left(), r.limits.memory_mb}, &g_cancel);
      }
      if (p.cancelled) {
        fs::remove_all(dir, ec);
        end = RunEnd::Cancelled;
        return nullptr;
      }
      const nlohmann::json report = read_json(dir / folder / "report.json");
      const Outcome o = classify_stage(st.name, p, read_text(dir / "logs" / (folder + ".err")), report,
                                       r.limits.time_s, r.limits.memory_mb);
      stages.push_back({{"stage", st.name},
                        {"mesher", st.per_mesher ? mesher : ""},
                        {"folder", folder},
                        {"exit_code", p.exited ? json(p.exit_code) : json(nullptr)},
                        {"signal", p.signal ? json(signal_name(p.signal)) : json(nullptr)},
                        {"status", to_string(o.status)},
                        {"seconds", p.seconds},
                        {"max_rss_mb", p.max_rss_mb}});
      const std::string tkey = std::string(st.name) + "_s";
      times[tkey] = times.value(tkey, 0.0) + p.seconds;
      if (report.is_object() && report.contains("timings") && report["timings"].contains("tetgen_s"))
        tetgen_s += report["timings"]["tetgen_s"].get<double>();
      if (o.status != RunStatus::Ok) {
        outcome = o;
        stop = true;
        break;
      }
    }
  }
  if (tetgen_s > 0) times["tetgen_s"] = tetgen_s;
  json figures = figures_of(dir, r);
  if (outcome.status == RunStatus::Ok) outcome = exactness_outcome(dir, r);
  if (r.keep_reports_only) keep_reports_only(dir);  // keep: reports
  times["total_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const json res = result_json(r, outcome, figures, times, stages, final_dir);
  write_text_file(dir / "result.json", res.dump(2) + "\n");  // last: its presence says the run is complete
  fs::rename(dir, final_dir, ec);
  if (ec && !fs::exists(final_dir / "result.json")) {  // a leftover without a result (removed by hand)
    fs::remove_all(final_dir, ec);
    fs::rename(dir, final_dir, ec);
  }
  if (ec) {  // another driver (a Slurm task) finished the same run first: keep that one
    fs::remove_all(dir, ec);
    end = RunEnd::AlreadyDone;
    return read_json(final_dir / "result.json");
  }
  end = RunEnd::Done;
  return res;
}

std::string clock_text(double s) {
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                   : fmt::format("{}:{:02}", t / 60, t % 60);
}

// Runs `todo` (indices into m.runs) with `jobs` workers at a time; progress on stderr.
int run_all(const Manifest& m, const std::vector<size_t>& todo, const fs::path& runs, int jobs,
            size_t already, size_t already_failed) {
  const std::string exe = self_exe();
  std::atomic<size_t> next{0};
  std::mutex mu;
  size_t done = 0, failed = already_failed, running = 0;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);
  auto progress = [&](bool final) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const size_t left = todo.size() - done - running;
    std::string eta = "";
    if (done > 0 && !final)
      eta = fmt::format(", about {} to go", clock_text(el / done * (left + running * 0.5)));
    std::cerr << fmt::format("{}sbrm batch: {}/{} done ({} failed), {} running, {} left{}; {} elapsed{}{}",
                             tty ? "\r" : "", done + already, todo.size() + already, failed, running, left,
                             already ? fmt::format(" ({} done before)", already) : "", clock_text(el), eta,
                             tty && !final ? "   " : "\n");
    std::cerr.flush();
  };
  auto worker = [&] {
    for (;;) {
      if (g_cancel.load()) return;
      const size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      {
        std::lock_guard lk(mu);
        ++running;
      }
      RunEnd end = RunEnd::Done;
      json res;
      try {
        res = execute_run(exe, m.runs[todo[k]], runs, end);
      } catch (const std::exception& e) {
        std::lock_guard lk(mu);
        if (error.empty()) error = e.what();
        g_cancel.store(true);
      }
      std::lock_guard lk(mu);
      --running;
      if (end != RunEnd::Cancelled && error.empty()) {
        ++done;
        if (res.is_object() && parse_run_status(res.value("status", "")) != RunStatus::Ok) ++failed;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < std::max(1, jobs); ++i) threads.emplace_back(worker);
  auto last = std::chrono::steady_clock::now() - std::chrono::hours(1);
  size_t last_done = static_cast<size_t>(-1);
  for (;;) {
    {
      std::lock_guard lk(mu);
      if (done + (error.empty() ? 0 : todo.size()) >= todo.size() || (g_cancel.load() && running == 0)) break;
      const auto now = std::chrono::steady_clock::now();
      if (tty ? now - last > std::chrono::milliseconds(500)
              : (done != last_done && now - last > std::chrono::seconds(5))) {
        progress(false);
        last = now;
        last_done = done;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : threads) t.join();
  progress(true);
  if (!error.empty()) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  if (g_cancel.load()) {
    std::cerr << "sbrm batch: interrupted; the finished runs are kept, rerun the same command to resume\n";
    return 130;
  }
  return 0;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int emit_slurm(const Manifest& m, const fs::path& out, int jobs) {
  const fs::path dir = out / "slurm";
  fs::create_directories(dir);
  double time_s = 0, memory_mb = 0;
  for (size_t i : m.distinct) {
    time_s = std::max(time_s, m.runs[i].limits.time_s);
    memory_mb = std::max(memory_mb, m.runs[i].limits.memory_mb);
  }
  const std::string exe = shell_quote(self_exe()),
                    man = shell_quote(fs::absolute(m.file).lexically_normal().string()),
                    o = shell_quote(fs::absolute(out).lexically_normal().string());
  const std::string name = m.name.empty() ? fs::path(m.file).stem().string() : m.name;
  const long minutes = std::lround(std::ceil(time_s * 1.1 / 60.0)) + 1;
  std::string s = "#!/bin/bash\n";
  s += fmt::format(
      "# Written by `sbrm batch {} -o {} --emit-slurm`: one array task per distinct run ({} runs).\n", m.file,
      out.string(), m.distinct.size());
  s += "# Submit: sbatch --parsable THIS; then, when it is done: sbrm batch MANIFEST -o OUT --gather\n";
  s += "# (or submit gather.sbatch with --dependency=afterany:JOBID).\n";
  s += fmt::format("#SBATCH --job-name=sbrm-{}\n", name);
  s += fmt::format("#SBATCH --array=0-{}{}\n", m.distinct.size() - 1,
                   jobs > 1 ? fmt::format("%{}", jobs) : "");
  s += fmt::format("#SBATCH --output={}/task-%a.out\n", fs::absolute(dir).lexically_normal().string());
  s += fmt::format("#SBATCH --error={}/task-%a.err\n", fs::absolute(dir).lexically_normal().string());
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += fmt::format("#SBATCH --time={}\n", minutes);
  if (memory_mb > 0) s += fmt::format("#SBATCH --mem={}M\n", static_cast<long>(std::ceil(memory_mb)));
  s += "set -euo pipefail\n";
  s += fmt::format("exec {} batch {} -o {} --task \"$SLURM_ARRAY_TASK_ID\"\n", exe, man, o);
  write_text_file(dir / "batch.sbatch", s);
  std::string g = "#!/bin/bash\n";
  g += "# Written by sbrm batch --emit-slurm: builds OUT/summary.csv and summary.json from the task "
       "folders.\n";
  g += fmt::format("#SBATCH --job-name=sbrm-{}-gather\n", name);
  g += fmt::format("#SBATCH --output={}/gather.out\n", fs::absolute(dir).lexically_normal().string());
  g += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --time=10\n";
  g += "set -euo pipefail\n";
  g += fmt::format("exec {} batch {} -o {} --gather\n", exe, man, o);
  write_text_file(dir / "gather.sbatch", g);
  std::cout << fmt::format("sbrm batch {}: {} distinct runs as a Slurm array\n", m.file, m.distinct.size());
  std::cout << fmt::format("  wrote     {}/batch.sbatch, {}/gather.sbatch\n", dir.string(), dir.string());
  std::cout << fmt::format(
      "  submit    JOB=$(sbatch --parsable {}/batch.sbatch) && sbatch --dependency=afterany:$JOB "
      "{}/gather.sbatch\n",
      dir.string(), dir.string());
  return 0;
}

}  // namespace

BatchCommand::BatchCommand(CLI::App& app) {
  cmd_ =
      app.add_subcommand("batch",
                         "Run many models or a perturbation sweep (a manifest), each run in its own worker "
                         "process with time and memory limits; resumable; OUT/summary.csv, summary.json");
  cmd_->add_option("MANIFEST", manifest_, "batch manifest (YAML; data/README.md, Batch manifests)")
      ->required();
  cmd_->add_option("-o,--output", out_,
                   "output folder: OUT/runs/ID/ per run, OUT/summary.csv, OUT/summary.json")
      ->required();
  cmd_->add_option("-j,--jobs", jobs_, "runs at a time (with --emit-slurm: array tasks at a time), 1 to 256")
      ->check(CLI::Range(1, kMaxBatchJobs));
  auto* t = cmd_->add_option("--task", task_, "run only distinct run I (0-based; a Slurm array task)")
                ->check(CLI::NonNegativeNumber);
  auto* g =
      cmd_->add_flag("--gather", gather_, "only build the summaries from OUT/runs (after a Slurm array)");
  auto* e = cmd_->add_flag("--emit-slurm", emit_slurm_,
                           "write OUT/slurm/batch.sbatch (an array, a task per run) and "
                           "OUT/slurm/gather.sbatch");
  t->excludes(g)->excludes(e);
  g->excludes(e);
}

int BatchCommand::run() const {
  Manifest m;
  try {
    m = read_manifest(manifest_);
  } catch (const InvalidInput& e) {
    return report_invalid(e, manifest_, "batch");
  }
  const fs::path out(out_), runs = out / "runs";
  std::error_code ec;
  fs::create_directories(runs, ec);
  if (ec) throw Error(fmt::format("cannot create the output folder '{}': {}", runs.string(), ec.message()));
  if (emit_slurm_) return emit_slurm(m, out, jobs_);

  if (!gather_) {
    std::vector<size_t> todo;
    size_t already = 0;
    if (task_ >= 0) {
      if (static_cast<size_t>(task_) >= m.distinct.size())
        throw InvalidInput(fmt::format("--task {}: the manifest {} has {} distinct runs (tasks 0..{})", task_,
                                       manifest_, m.distinct.size(), m.distinct.size() - 1));
      todo.push_back(m.distinct[task_]);
    } else {
      todo = m.distinct;
    }
    remove_stale_staging(runs);
    std::vector<size_t> left;
    size_t already_failed = 0;
    for (size_t i : todo)
      if (const auto res = read_json(runs / m.runs[i].id / "result.json"); res.is_object()) {
        ++already;
        already_failed += parse_run_status(res.value("status", "")) != RunStatus::Ok;
      } else {
        left.push_back(i);
      }
    std::cerr << fmt::format(
        "sbrm batch {}: {} rows, {} distinct runs; {} with a result already, {} to run{}\n", manifest_,
        m.runs.size(), m.distinct.size(), already, left.size(),
        task_ >= 0 ? fmt::format(" (task {})", task_) : "");
    set_stop_hook(on_stop_signal);  // core/stop_signals.hpp: a stop ends the batch as interrupted
    const int rc = run_all(m, left, runs, jobs_, already, already_failed);
    if (rc != 0) return rc;
    if (task_ >= 0) {
      const json res = read_json(runs / m.runs[todo[0]].id / "result.json");
      std::cout << fmt::format("sbrm batch task {}: run {} ({}): {}\n", task_, m.runs[todo[0]].id,
                               m.runs[todo[0]].label, res.is_object() ? res.value("status", "?") : "?");
      return 0;
    }
  }
  const json s = write_summaries(m, out);
  // OUT/index.html: the batch's page (its runs' pages linked), written whole then renamed.
  write_text_file(out / ".index.html.tmp", batch_page(nlohmann::ordered_json::parse(s.dump()), out));
  std::filesystem::rename(out / ".index.html.tmp", out / "index.html");
  std::cout << summary_text(s, out);
  std::cout << fmt::format("  the page  {}/index.html\n", out.string());
  return s["counts"].contains(to_string(RunStatus::Missing)) ? 2 : 0;
}

}  // namespace sbrm::app
