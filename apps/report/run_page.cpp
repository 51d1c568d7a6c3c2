// OUT/index.html of a run, of sbrm compare and of sbrm batch (apps/report/run_page.hpp): plain HTML and
// CSS, the pictures inline, no script and no network.

#include "apps/report/run_page.hpp"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "apps/report/pictures.hpp"

namespace sbrm::app {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// A JSON value as table-cell text: numbers to 6 significant digits, short arrays joined.
std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return escape(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_array()) {
    std::string s;
    for (const auto& x : v) {
      if (x.is_structured()) return escape(v.dump());
      s += (s.empty() ? "" : ", ") + cell(x);
    }
    return s;
  }
  return escape(v.dump());
}

// Key/value rows of an object's scalar (and short-array) members, nested objects flattened with
// dotted keys; `skip` leaves members out (those shown elsewhere).
void kv_rows(const json& o, const std::string& prefix, std::string& out, const std::set<std::string>& skip) {
  for (const auto& [k, v] : o.items()) {
    if (skip.count(k)) continue;
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object())
      kv_rows(v, key, out, {"histogram"});
    else if (v.is_array() && !v.empty() && v.front().is_structured())
      out += fmt::format("<tr><th>{}</th><td>{} entries (report.json)</td></tr>\n", escape(key), v.size());
    else
      out += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", escape(key), cell(v));
  }
}
std::string kv_table(const json& o, const std::set<std::string>& skip = {}) {
  std::string rows;
  if (o.is_object()) kv_rows(o, "", rows, skip);
  return "<table class=\"kv\">\n" + rows + "</table>\n";
}

// A table of an array of objects: one row each, the columns in the order the first row has them
// (nested objects flattened one level).
std::string records_table(const json& a, size_t max_rows = 200) {
  if (!a.is_array() || a.empty()) return "<p>none</p>\n";
  std::vector<std::string> cols;
  auto add_cols = [&](const json& r) {
    for (const auto& [k, v] : r.items()) {
      if (v.is_object()) {
        for (const auto& [k2, v2] : v.items())
          if (!v2.is_structured() && std::find(cols.begin(), cols.end(), k + "." + k2) == cols.end())
            cols.push_back(k + "." + k2);
      } else if (std::find(cols.begin(), cols.end(), k) == cols.end()) {
        cols.push_back(k);
      }
    }
  };
  for (const auto& r : a)
    if (r.is_object()) add_cols(r);
  std::string s = "<table class=\"rec\">\n<tr>";
  for (const auto& c : cols) s += "<th>" + escape(c) + "</th>";
  s += "</tr>\n";
  size_t n = 0;
  for (const auto& r : a) {
    if (++n > max_rows) {
      s += fmt::format("<tr><td colspan=\"{}\">... {} more rows in the JSON file</td></tr>\n", cols.size(),
                       a.size() - max_rows);
      break;
    }
    s += "<tr>";
    for (const auto& c : cols) {
      const auto dot = c.find('.');
      const json* v = nullptr;
      if (dot == std::string::npos) {
        if (r.contains(c)) v = &r[c];
      } else if (r.contains(c.substr(0, dot)) && r[c.substr(0, dot)].is_object() &&
                 r[c.substr(0, dot)].contains(c.substr(dot + 1))) {
        v = &r[c.substr(0, dot)][c.substr(dot + 1)];
      }
      s += "<td>" + (v ? cell(*v) : std::string()) + "</td>";
    }
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

const char* kStyle = R"(<style>
body{font-family:sans-serif;margin:1.5em auto;max-width:1200px;padding:0 1em;color:#222}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
pre.summary{background:#f4f6f8;border:1px solid #d0d7de;padding:.8em;overflow-x:auto;font-size:.85em}
figure{margin:1em 0}figure svg{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#555}
table{border-collapse:collapse;font-size:.85em;margin:.5em 0}th,td{border:1px solid #d0d7de;padding:.2em .5em;text-align:left}
table.kv th{background:#f4f6f8;font-weight:normal;font-family:monospace}table.rec th{background:#f4f6f8}
.bad{color:#b00}.ok{color:#070}.side{display:flex;gap:1em;flex-wrap:wrap}.side>div{flex:1;min-width:420px}
ul.files{columns:3;font-family:monospace;font-size:.9em}
</style>
)";

std::string head(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
      "charset=\"utf-8\">\n<title>{}</title>\n{}</head>\n<body>\n",
      escape(title), kStyle);
}

std::string figures(const std::vector<PagePicture>& pictures) {
  std::string s;
  for (const auto& p : pictures) {
    if (p.svg.empty()) continue;
    // The SVG's own XML declaration has no place inside HTML.
    std::string svg = p.svg;
    if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find("?>") + 2);
    s += fmt::format("<figure>\n{}\n<figcaption>{} (<a href=\"{}\">{}</a>)</figcaption>\n</figure>\n", svg,
                     escape(p.caption), escape(p.file), escape(p.file));
  }
  return s;
}

std::string file_list(const std::vector<std::string>& files) {
  std::string s = "<h2>Files</h2>\n<ul class=\"files\">\n";
  for (const auto& f : files) s += fmt::format("<li><a href=\"{}\">{}</a></li>\n", escape(f), escape(f));
  return s + "</ul>\n";
}

std::string json_details(const json& j, const std::string& name) {
  return fmt::format("<details><summary>{} in full</summary>\n<pre>{}</pre>\n</details>\n", escape(name),
                     escape(j.dump(2)));
}

// The region table: tets, mesh volume, exact PLC volume and their relative difference.
std::string regions_table(const json& mesh) {
  if (!mesh.contains("regions")) return "";
  return "<h2>Regions: mesh volumes against the exact PLC volumes</h2>\n" + records_table(mesh["regions"]);
}

}  // namespace

std::string read_svg(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string run_page(const json& r, const std::string& summary, const std::vector<PagePicture>& pictures,
                     const std::vector<std::string>& files) {
  const std::string command = r.value("command", std::string("run"));
  const std::string name = r.contains("model") ? r["model"].value("name", std::string()) : "";
  const std::string file = r.contains("model") ? r["model"].value("file", std::string()) : "";
  std::string s = head(fmt::format("sbrm {}: {}", command, name));
  s += fmt::format("<h1>sbrm {}: {}</h1>\n<p>model file <code>{}</code>; sbrm {}; {}</p>\n", escape(command),
                   escape(name), escape(file), escape(r.value("sbrm_version", std::string())),
                   r.value("ok", false) ? "<b class=\"ok\">ok</b>" : "<b class=\"bad\">failed</b>");
  s += "<h2>Summary</h2>\n<pre class=\"summary\">" + escape(summary) + "</pre>\n";
  s += "<h2>Pictures</h2>\n" + figures(pictures);
  if (r.contains("mesh")) s += regions_table(r["mesh"]);
  if (r.contains("mesh")) s += "<h2>Mesh</h2>\n" + kv_table(r["mesh"], {"regions", "wells"});
  if (r.contains("quality")) s += "<h2>Quality</h2>\n" + kv_table(r["quality"]);
  if (r.contains("mesh_dual")) s += "<h2>Median-dual figures (isotropic K)</h2>\n" + kv_table(r["mesh_dual"]);
  if (r.contains("improvement") && r["improvement"].value("enabled", false)) {
    s += "<h2>Improvement stage</h2>\n<div class=\"side\"><div><h3>mesher's mesh</h3>" +
         kv_table(r["improvement"]["before"]) + "</div><div><h3>improved (written)</h3>" +
         kv_table(r["improvement"]["after"]) + "</div></div>\n";
  }
  if (r.contains("simulation")) {
    s += "<h2>Simulation and production</h2>\n" + kv_table(r["simulation"]);
    if (r.contains("dual")) s += kv_table(r["dual"], {"wrong_sign_edges_per_region"});
  }
  if (r.contains("conformity")) {
    s += "<h2>Conformity</h2>\n" + kv_table(r["conformity"], {"surfaces"});
    if (r["conformity"].contains("surfaces")) s += records_table(r["conformity"]["surfaces"]);
  }
  if (r.contains("exactness")) s += "<h2>Exactness</h2>\n" + kv_table(r["exactness"]);
  if (r.contains("geometry")) {
    s += "<h2>PLC geometry: the bound of the smallest dihedral angle</h2>\n" +
         kv_table(r["geometry"], {"junctions"});
    if (r["geometry"].contains("junctions")) s += records_table(r["geometry"]["junctions"], 30);
  }
  if (r.contains("plc")) {
    s += "<h2>PLC</h2>\n" + kv_table(r["plc"], {"surfaces", "regions"});
    if (r["plc"].contains("regions")) s += records_table(r["plc"]["regions"]);
  }
  if (r.contains("counts")) s += "<h2>Model</h2>\n" + kv_table(r["counts"]);
  if (r.contains("patches")) s += records_table(r["patches"]);
  if (r.contains("timings"))
    s += "<h2>Timings [s] and peak memory [MiB] (the keys ending in _mb)</h2>\n" + kv_table(r["timings"]);
  s += file_list(files);
  s += json_details(r, "report.json");
  return s + "</body>\n</html>\n";
}

std::string compare_page(const json& c, const std::string& summary, const std::vector<PagePicture>& pictures,
                         const std::vector<std::string>& files) {
  const std::string name = c.contains("model") ? c["model"].value("name", std::string()) : "";
  std::string s = head("sbrm compare: " + name);
  s += fmt::format("<h1>sbrm compare: {}</h1>\n", escape(name));
  s += "<h2>Summary</h2>\n<pre class=\"summary\">" + escape(summary) + "</pre>\n";
  // The meshers side by side: one column each, the same rows (every figure of each mesher's entry).
  std::vector<std::string> keys;
  for (const char* k : {"tetgen", "tetgen_improved", "cgal"})
    if (c.contains(k)) keys.push_back(k);
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::string>> values;
  for (size_t i = 0; i < keys.size(); ++i)
    for (const char* part : {"mesh", "quality", "dual", "conformity", "exactness", "improvement"}) {
      if (!c[keys[i]].contains(part)) continue;
      std::string rows;
      kv_rows(c[keys[i]][part], part, rows, {"regions", "wells", "surfaces"});
      // kv_rows gives <tr><th>key</th><td>value</td></tr> lines: split them back into pairs.
      for (size_t at = 0; (at = rows.find("<tr><th>", at)) != std::string::npos;) {
        const size_t k0 = at + 8, k1 = rows.find("</th><td>", k0), v1 = rows.find("</td></tr>", k1);
        const std::string key = rows.substr(k0, k1 - k0), value = rows.substr(k1 + 9, v1 - k1 - 9);
        if (!values.count(key)) order.push_back(key);
        auto& v = values[key];
        v.resize(keys.size());
        v[i] = value;
        at = v1;
      }
    }
  s += "<h2>The meshers side by side</h2>\n<table class=\"rec\">\n<tr><th></th>";
  for (const auto& k : keys) s += "<th>" + escape(k) + "</th>";
  s += "</tr>\n";
  for (const auto& key : order) {
    s += "<tr><th>" + key + "</th>";
    for (const auto& v : values[key]) s += "<td>" + v + "</td>";
    s += "</tr>\n";
  }
  s += "</table>\n";
  for (const auto& k : keys) {
    const json& m = c[k];
    s += "<h3>" + escape(k) + ": regions and surface fidelity</h3>\n";
    if (m.contains("mesh") && m["mesh"].contains("regions")) s += records_table(m["mesh"]["regions"]);
    if (m.contains("surface_fidelity") && m["surface_fidelity"].contains("surfaces"))
      s += records_table(m["surface_fidelity"]["surfaces"]);
  }
  s += "<h2>Pictures</h2>\n" + figures(pictures);
  s += file_list(files);
  s += json_details(c, "compare.json");
  return s + "</body>\n</html>\n";
}

std::string batch_page(const json& sm, const fs::path& out) {
  std::string s = head("sbrm batch: " + sm.value("name", std::string()));
  s += fmt::format("<h1>sbrm batch: {}</h1>\n<p>manifest <code>{}</code>: {} rows, {} distinct runs</p>\n",
                   escape(sm.value("name", std::string())), escape(sm.value("manifest", std::string())),
                   sm.value("rows", 0), sm.value("distinct_runs", 0));
  s += "<h2>Status counts</h2>\n" + kv_table(sm["counts"]);
  if (sm.contains("sweep")) {
    s += "<h2>Failures per amplitude</h2>\n<table class=\"rec\">\n<tr><th>amplitude "
         "[m]</th><th>runs</th><th>failed</th>"
         "<th>counts</th><th>reasons</th></tr>\n";
    for (const auto& a : sm["sweep"]["per_amplitude"]) {
      std::string counts, reasons;
      for (const auto& [k, v] : a["counts"].items())
        counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", k, v.dump());
      for (const auto& r : a["reasons"])
        reasons += fmt::format("{}{} &times;{}", reasons.empty() ? "" : "; ",
                               escape(r["reason"].get<std::string>()), r["runs"].dump());
      s += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       cell(a["amplitude_m"]), cell(a["runs"]), cell(a["failed"]), escape(counts), reasons);
    }
    s += "</table>\n";
  }
  if (sm.contains("quality")) {
    json rows = json::array();
    for (const auto& [k, v] : sm["quality"].items()) {
      json r = {{"figure", k}};
      for (const auto& [k2, v2] : v.items()) r[k2] = v2;
      rows.push_back(r);
    }
    s += "<h2>Quality distributions over the meshed runs</h2>\n" + records_table(rows);
  }
  // A row per run, linking its page: the last stage folder with an index.html, else its result.json.
  s += "<h2>Runs</h2>\n<table "
       "class=\"rec\">\n<tr><th>#</th><th>label</th><th>status</th><th>code</th><th>tets</th>"
       "<th>aspect max</th><th>&gt;6</th><th>dihedral min</th><th>message</th><th>page</th></tr>\n";
  for (const auto& r : sm["table"]) {
    const std::string id = r.value("run_id", std::string());
    const fs::path dir = out / "runs" / id;
    std::string link;
    std::error_code ec;
    if (!id.empty() && fs::is_directory(dir, ec)) {
      std::vector<std::string> pages;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_directory() && fs::exists(e.path() / "index.html"))
          pages.push_back(e.path().filename().string());
      std::sort(pages.begin(), pages.end());
      for (const auto& p : pages)
        link += fmt::format("<a href=\"runs/{}/{}/index.html\">{}</a> ", escape(id), escape(p), escape(p));
      if (link.empty() && fs::exists(dir / "result.json"))
        link = fmt::format("<a href=\"runs/{}/result.json\">result.json</a>", escape(id));
    }
    const std::string status = r.value("status", std::string());
    s += fmt::format(
        "<tr><td>{}</td><td>{}</td><td "
        "class=\"{}\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></"
        "tr>\n",
        cell(r["index"]), cell(r["label"]), status == "ok" ? "ok" : "bad", escape(status), cell(r["code"]),
        cell(r.value("tets", json())), cell(r.value("aspect_ratio_max", json())),
        cell(r.value("fraction_aspect_above_6", json())), cell(r.value("dihedral_min_deg", json())),
        cell(r["message"]), link);
  }
  s += "</table>\n";
  s += file_list({"summary.csv", "summary.json"});
  return s + "</body>\n</html>\n";
}

}  // namespace sbrm::app
