// The summaries of a batch, from the runs' result.json files.

#include "apps/batch/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "apps/batch/worker.hpp"
#include "core/io/output_dir.hpp"

namespace sbrm::app::batch {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// Summary columns: the row's spec, the result, the figures, then the wall times.
const char* const kColumns[] = {"index",
                                "label",
                                "run_id",
                                "model",
                                "amplitude_m",
                                "variant",
                                "mesh_size_m",
                                "mesher",
                                "stages",
                                "status",
                                "code",
                                "meaning",
                                "message",
                                "plc_triangles",
                                "nodes",
                                "tets",
                                "aspect_ratio_max",
                                "fraction_aspect_above_6",
                                "dihedral_min_deg",
                                "dihedral_max_deg",
                                "radius_edge_max",
                                "volume_rel_error",
                                "mass_balance_rel",
                                "field_cum_oil_sm3",
                                "water_breakthrough_time_s",
                                "check_s",
                                "mesh_s",
                                "tetgen_s",
                                "total_s"};

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string csv_field(const json& v) {
  std::string s;
  if (v.is_null()) return "";
  if (v.is_string())
    s = v.get<std::string>();
  else if (v.is_number_float())
    s = fmt::format("{:.10g}", v.get<double>());
  else
    s = v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

json distribution(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    return v[static_cast<size_t>(std::lround(f * static_cast<double>(v.size() - 1)))];
  };
  double sum = 0;
  for (double x : v) sum += x;
  return {{"runs", v.size()},
          {"min", v.front()},
          {"p10", q(0.1)},
          {"median", q(0.5)},
          {"p90", q(0.9)},
          {"max", v.back()},
          {"mean", sum / static_cast<double>(v.size())}};
}

void write_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
  write_text_file(tmp, text);
  fs::rename(tmp, path);
}

}  // namespace

// One row per manifest row, from its run's result.json (a run two rows share is read once).
json summary_rows(const Manifest& m, const fs::path& out) {
  json rows = json::array();
  std::map<std::string, json> results;
  for (const RunSpec& r : m.runs) {
    auto it = results.find(r.id);
    if (it == results.end()) it = results.emplace(r.id, read_json(out / "runs" / r.id / "result.json")).first;
    const json& res = it->second;
    json row;
    row["index"] = r.index;
    row["label"] = r.label;
    row["run_id"] = r.id;
    row["model"] = r.model;
    row["amplitude_m"] = r.amplitude ? json(*r.amplitude) : json(nullptr);
    row["variant"] = r.variant ? json(*r.variant) : json(nullptr);
    row["mesh_size_m"] = r.mesh_size ? json(*r.mesh_size) : json(nullptr);
    row["mesher"] = join(r.meshers, "+");
    row["stages"] = join(r.stages, "+");
    if (res.is_object()) {
      for (const char* k : {"status", "code", "meaning", "message"}) row[k] = res.value(k, "");
      const json& f = res.contains("figures") ? res["figures"] : json::object();
      for (const char* k : {"plc_triangles", "nodes", "tets", "aspect_ratio_max", "fraction_aspect_above_6",
                            "dihedral_min_deg", "dihedral_max_deg", "radius_edge_max", "volume_rel_error",
                            "mass_balance_rel", "field_cum_oil_sm3", "water_breakthrough_time_s"})
        row[k] = f.contains(k) ? f[k] : json(nullptr);
      const json& t = res.contains("times") ? res["times"] : json::object();
      for (const char* k : kTimingColumns) row[k] = t.contains(k) ? t[k] : json(nullptr);
    } else {
      row["status"] = to_string(RunStatus::Missing);
      row["code"] = row["meaning"] = "";
      row["message"] = "no result: the run has not finished (rerun the batch, or run its --task)";
    }
    rows.push_back(std::move(row));
  }

  return rows;
}

// Quality across the meshed runs (each distinct run once).
json quality_distributions(const json& rows) {
  json quality = json::object();
  for (const char* k : {"nodes", "tets", "aspect_ratio_max", "fraction_aspect_above_6", "dihedral_min_deg",
                        "dihedral_max_deg", "radius_edge_max", "volume_rel_error"}) {
    std::vector<double> v;
    std::map<std::string, bool> seen;
    for (const json& r : rows)
      if (r.contains(k) && r[k].is_number() && !seen[r["run_id"].get<std::string>()]) {
        seen[r["run_id"].get<std::string>()] = true;
        v.push_back(r[k].get<double>());
      }
    if (!v.empty()) quality[k] = distribution(v);
  }
  return quality;
}

// For a sweep: per amplitude, the counts and the reasons of the failures.
json sweep_summary(const json& rows) {
  std::vector<double> amps;
  for (const json& r : rows)
    if (r["amplitude_m"].is_number() &&
        std::find(amps.begin(), amps.end(), r["amplitude_m"].get<double>()) == amps.end())
      amps.push_back(r["amplitude_m"].get<double>());
  std::sort(amps.begin(), amps.end());
  json per = json::array();
  json first_failure = nullptr;
  for (double a : amps) {
    json e;
    e["amplitude_m"] = a;
    size_t n = 0, failed = 0;
    json c = json::object();
    std::map<std::string, size_t> reasons;
    std::vector<std::string> reason_order;
    for (const json& r : rows) {
      if (!r["amplitude_m"].is_number() || r["amplitude_m"].get<double>() != a) continue;
      ++n;
      const std::string st = r["status"];
      c[st] = c.value(st, 0) + 1;
      if (parse_run_status(st) == RunStatus::Ok) continue;
      ++failed;
      const std::string why = fmt::format("{}{}{}", st, r["code"].get<std::string>().empty() ? "" : ": ",
                                          r["code"].get<std::string>());
      if (!reasons.count(why)) reason_order.push_back(why);
      ++reasons[why];
    }
    std::sort(reason_order.begin(), reason_order.end(), [&](const std::string& x, const std::string& y) {
      return reasons[x] != reasons[y] ? reasons[x] > reasons[y] : x < y;
    });
    json rs = json::array();
    for (const auto& w : reason_order) rs.push_back({{"reason", w}, {"runs", reasons[w]}});
    e["runs"] = n;
    e["failed"] = failed;
    e["counts"] = c;
    e["reasons"] = rs;
    if (failed > 0 && first_failure.is_null()) first_failure = a;
    per.push_back(std::move(e));
  }
  return {{"first_failing_amplitude_m", first_failure}, {"per_amplitude", per}};
}

json write_summaries(const Manifest& m, const fs::path& out) {
  const json rows = summary_rows(m, out);
  json s;
  s["manifest"] = m.file;
  s["name"] = m.name;
  s["rows"] = rows.size();
  s["distinct_runs"] = m.distinct.size();
  json counts = json::object();
  for (const RunStatus status : kAllRunStatuses) {
    const char* st = to_string(status);
    const auto n = std::count_if(rows.begin(), rows.end(), [&](const json& r) { return r["status"] == st; });
    if (n > 0) counts[st] = n;
  }
  s["counts"] = counts;
  s["quality"] = quality_distributions(rows);
  if (m.has_sweep) s["sweep"] = sweep_summary(rows);
  s["columns"] = kColumns;
  s["timing_columns"] = kTimingColumns;
  s["table"] = rows;

  std::string csv;
  for (size_t i = 0; i < std::size(kColumns); ++i) csv += (i ? "," : "") + std::string(kColumns[i]);
  csv += "\n";
  for (const json& r : rows) {
    // A missing run's row has no figure columns: operator[] of a const json on a missing key is
    // undefined (it read past the row's end and crashed the dump of a garbage value, SIGSEGV).
    for (size_t i = 0; i < std::size(kColumns); ++i)
      csv += (i ? "," : "") + (r.contains(kColumns[i]) ? csv_field(r[kColumns[i]]) : std::string());
    csv += "\n";
  }
  write_atomic(out / "summary.csv", csv);
  write_atomic(out / "summary.json", s.dump(2) + "\n");
  return s;
}

std::string summary_text(const json& s, const fs::path& out) {
  std::string t = fmt::format("sbrm batch {}: {} rows, {} distinct runs\n", s["manifest"].get<std::string>(),
                              s["rows"].get<size_t>(), s["distinct_runs"].get<size_t>());
  std::string c;
  for (const auto& [k, v] : s["counts"].items())
    c += fmt::format("{}{} {}", c.empty() ? "" : ", ", k, v.get<size_t>());
  t += "  status    " + c + "\n";
  if (s["quality"].contains("tets")) {
    const json& q = s["quality"];
    t += fmt::format(
        "  meshes    {} meshed runs: tets {:g}..{:g} (median {:g}); aspect ratio max {:.3g}..{:.3g}; "
        "smallest dihedral {:.3g}..{:.3g} deg\n",
        q["tets"]["runs"].get<size_t>(), q["tets"]["min"].get<double>(), q["tets"]["max"].get<double>(),
        q["tets"]["median"].get<double>(), q["aspect_ratio_max"]["min"].get<double>(),
        q["aspect_ratio_max"]["max"].get<double>(), q["dihedral_min_deg"]["min"].get<double>(),
        q["dihedral_min_deg"]["max"].get<double>());
  }
  if (s.contains("sweep")) {
    for (const json& a : s["sweep"]["per_amplitude"]) {
      std::string why;
      for (const json& r : a["reasons"])
        why += fmt::format("{}{} x{}", why.empty() ? "" : ", ", r["reason"].get<std::string>(),
                           r["runs"].get<size_t>());
      t += fmt::format("  a={:<7g} {} of {} failed{}{}\n", a["amplitude_m"].get<double>(),
                       a["failed"].get<size_t>(), a["runs"].get<size_t>(), why.empty() ? "" : ": ", why);
    }
  }
  t += fmt::format("  wrote     {}/summary.csv, summary.json\n", out.string());
  return t;
}

}  // namespace sbrm::app::batch
