#include "support/calibrate_io.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <charconv>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <regex>
#include <sstream>
#include <string_view>

#include "support/json_input.hpp"
#include "smear/sdem/packing.hpp"
#include "support/sdem_case.hpp"

namespace smear::cli {
namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

// Physical ranges of a fit case, the same for a CASES.csv row and a result.json
// (docs/calibration.md, "CASES.csv"). Bounded so that V/Lf = [cot θc − cot θs]·Tc²/Lf can
// neither overflow nor underflow to 0 and the fit stays well scaled: Tc from 1 µm to
// 100 km, Lf from 1 µm to 1000 km, a smear of 0 (none) or 1 nm to 100 km, grains of at
// most 1 m.
const Range kAngleDeg = Range::half_open(0, 90);
const Range kClayThicknessM = Range::closed(1e-6, 1e5);
const Range kTraceLengthM = Range::closed(1e-6, 1e6);
const Range kSmearThicknessM = Range::closed(0, 1e5);
constexpr double kMinSmearM = 1e-9;  // a smear thinner than 1 nm is none: give 0
const Range kGrainDiameterM = Range::closed(0, 1);

/// A Slurm time limit as sbatch --time takes it: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM,
/// D-HH:MM:SS, UNLIMITED or INFINITE. The first field is any count; the fields after it are
/// minutes or seconds (0-59), and hours after a day count are 0-23 (sbatch would quietly
/// carry "25:99:99" over, which is more likely a typo than a wish).
bool slurm_time_valid(const std::string& t) {
  if (t == "UNLIMITED" || t == "INFINITE") return true;
  if (t.size() > 32) return false;  // std::regex recurses per character (a 10^5-digit time crashed)
  static const std::regex kForm(R"(^(?:(\d+)-)?(\d+)(?::(\d+))?(?::(\d+))?$)");
  std::smatch m;
  if (!std::regex_match(t, m, kForm)) return false;
  // a bounded field's value; the first field and a day count may have any number of digits
  auto at_most = [&](int k, int limit) {
    const std::string f = m[k].str();
    return f.size() <= 6 && std::stoi(f) <= limit;
  };
  const bool has_day = m[1].matched;
  if (has_day && !at_most(2, 23)) return false;
  if (m[3].matched && !at_most(3, 59)) return false;
  if (m[4].matched && !at_most(4, 59)) return false;
  // without a day count, "MM:SS" and "HH:MM:SS": the first field is free
  return true;
}

/// The message for a measured smear thickness in (0, 1 nm), or "" when it is in range.
std::string smear_below_floor(double v) {
  if (!(v > 0.0 && v < kMinSmearM)) return {};
  return format_value(v) + " m is below 1e-09 m (1 nm): give 0 for no smear";
}

std::vector<fs::path> preset_dirs(const DataDirs& dirs) {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) out.push_back(exe.parent_path().parent_path() / "share" / "smear" / "cases");
  if (!dirs.installed_data_dir.empty()) out.push_back(fs::path(dirs.installed_data_dir) / "cases");
  if (!dirs.source_data_dir.empty()) out.push_back(fs::path(dirs.source_data_dir) / "cases");
  return out;
}

std::vector<double> number_list(const JsonNode& root, const std::string& key, const Range& range) {
  std::vector<double> out;
  if (!root.has(key)) return out;
  for (const auto& e : root.array(key)) out.push_back(e.as_number(range));
  return out;
}

ojson read_ordered(const std::string& path) {
  const std::string text = read_input_text(path, "JSON");
  try {
    return ojson::parse(text);
  } catch (const std::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace

std::string find_case_preset(const std::string& name, const DataDirs& dirs) {
  const bool safe = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '-' || ch == '_';
  });
  if (!safe) throw InputError("preset \"" + name + "\": a preset name has only letters, digits, '-' and '_'");
  std::set<std::string> available;
  std::error_code ec;
  for (const auto& dir : preset_dirs(dirs)) {
    const fs::path p = dir / (name + ".json");
    if (fs::is_regular_file(p, ec)) return p.string();
    if (fs::is_directory(dir, ec))
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".json") available.insert(e.path().stem().string());
  }
  std::string list;
  for (const auto& a : available) list += (list.empty() ? "" : ", ") + a;
  throw InputError("preset \"" + name + "\" not found in data/cases/ (available: " +
                   (list.empty() ? "none" : list) + ")");
}

SweepInput load_sweep_file(const std::string& path, const DataDirs& dirs) {
  const JsonNode root = JsonNode::load_file(path);
  root.require_object();
  root.allow_only({"name", "description", "preset", "base_case", "design", "phi_clay_deg",
                   "clay_thickness_m", "phi_sand_deg", "throw_m", "replicates",
                   "min_upper_sand_thickness_m", "slurm"});
  SweepInput in;
  in.sweep_file = path;
  in.name = root.string_or("name", fs::path(path).stem().string());
  if (in.name.empty() || in.name.find_first_of("/\\ \t\n") != std::string::npos)
    root.at("name").fail("\"" + in.name + "\" must be non-empty without spaces or slashes");
  const bool has_preset = root.has("preset"), has_case = root.has("base_case");
  if (has_preset == has_case)
    root.fail("give exactly one of \"preset\" (a name in data/cases/) and \"base_case\" (a case file)");
  if (has_preset) {
    in.preset = root.string("preset");
    try {
      in.base_case_file = find_case_preset(in.preset, dirs);
    } catch (const InputError& e) {
      root.at("preset").fail(e.what());
    }
  } else {
    fs::path p = root.string("base_case");
    if (p.empty()) root.at("base_case").fail("is empty: give the path of a case file (data/cases/*.json)");
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    in.base_case_file = p.lexically_normal().string();
  }
  // The base must be a valid case (the sandbox's loader checks it), then we edit its JSON.
  // Its errors name the sweep's key too (they named only the base file; fuzz review).
  const LoadedSdemCase loaded = [&] {
    try {
      return load_sdem_case_file(in.base_case_file);
    } catch (const InputError& e) {
      throw InputError(path + ": " + (has_case ? "base_case" : "preset") + ": " + e.what());
    }
  }();
  in.base_case = read_ordered(in.base_case_file);

  const ojson& layers = in.base_case.at("layers");
  std::optional<std::size_t> source;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const ojson& l = layers[i];
    const bool clay = l.value("lithology", "") == "clay";
    const bool marker = l.contains("marker") && l["marker"].is_boolean() ? l["marker"].get<bool>() : clay;
    if (marker) source = i;
  }
  const std::string base_where = in.base_case_file + ": layers";
  if (!source) throw InputError(base_where + ": no source bed (a \"clay\" layer) to vary");
  if (*source == 0)
    throw InputError(base_where + "[0]: the source bed is the top layer; the sweep keeps the box "
                     "height by changing the layer above it, so one is needed");
  in.clay_layer = *source;
  in.upper_layer = *source - 1;
  const ojson& clay = layers[in.clay_layer];
  in.base.phi_clay_deg = clay.at("friction_angle_deg").get<double>();
  in.base.clay_thickness_m = clay.at("thickness_m").get<double>();
  in.base.upper_sand_thickness_m = layers[in.upper_layer].at("thickness_m").get<double>();
  in.base.phi_sand_deg = layers[in.upper_layer].at("friction_angle_deg").get<double>();
  for (std::size_t i = 0; i < layers.size(); ++i)
    if (i != in.clay_layer && layers[i].value("lithology", "") == "sand") {
      in.base.phi_sand_deg = layers[i].at("friction_angle_deg").get<double>();
      break;
    }
  in.base.throw_m = in.base_case.at("fault").at("throw_m").get<double>();
  in.base.seed = loaded.config.seed;

  const std::string design = root.choice_or("design", "paper", {"paper", "grid"});
  calibrate::sweep_design_from_string(design, &in.spec.design);
  in.spec.phi_clay_deg = number_list(root, "phi_clay_deg", Range::closed(0, 89));
  in.spec.clay_thickness_m = number_list(root, "clay_thickness_m", Range::open_closed(0, 10));
  in.spec.phi_sand_deg = number_list(root, "phi_sand_deg", Range::closed(0, 89));
  in.spec.throw_m = number_list(root, "throw_m", Range::open_closed(0, 10));
  // A key given as [] means "not varied": the base value only (an absent key: the default).
  if (root.has("phi_clay_deg") && in.spec.phi_clay_deg.empty())
    in.spec.phi_clay_deg = {in.base.phi_clay_deg};
  if (root.has("clay_thickness_m") && in.spec.clay_thickness_m.empty())
    in.spec.clay_thickness_m = {in.base.clay_thickness_m};
  in.spec.replicates = static_cast<int>(root.integer_or("replicates", 1, 1, 1000));
  in.spec.min_upper_sand_thickness_m =
      root.number_or("min_upper_sand_thickness_m", 2.0 * loaded.config.radius_max_m,
                     Range::non_negative());
  if (auto s = root.find("slurm")) {
    s->require_object();
    s->allow_only({"time", "cpus_per_task", "partition", "mem", "max_parallel"});
    in.slurm.time = s->string_or("time", in.slurm.time);
    in.slurm.cpus_per_task = static_cast<int>(s->integer_or("cpus_per_task", 2, 1, 1024));
    in.slurm.partition = s->string_or("partition", "");
    in.slurm.mem = s->string_or("mem", "");
    in.slurm.max_parallel = static_cast<int>(s->integer_or("max_parallel", 0, 0, 100000));
    for (const char* key : {"time", "partition", "mem"})
      if (auto v = s->find(key); v && v->as_string().find_first_of(" \t\n'\"$`\\") != std::string::npos)
        v->fail("must not contain spaces, quotes or shell characters");
    // sbatch --time formats; anything else would only fail at submission (found by helper qa)
    if (auto v = s->find("time"); v && !slurm_time_valid(in.slurm.time))
      v->fail("\"" + in.slurm.time + "\" is not a Slurm time limit (MM, MM:SS, HH:MM:SS, D-HH, "
              "D-HH:MM, D-HH:MM:SS or UNLIMITED; after the first field minutes and seconds "
              "are 0-59, and hours 0-23 after a day count)");
  }
  return in;
}

ojson make_case_document(const SweepInput& sweep, const calibrate::PlannedCase& c) {
  ojson doc = sweep.base_case;
  const std::string base_name = doc.value("name", fs::path(sweep.base_case_file).stem().string());
  doc["name"] = base_name + "-" + c.id;
  doc["particles"]["seed"] = c.seed;
  ojson& layers = doc["layers"];
  layers[sweep.clay_layer]["friction_angle_deg"] = c.phi_clay_deg;
  layers[sweep.clay_layer]["thickness_m"] = c.clay_thickness_m;
  layers[sweep.upper_layer]["thickness_m"] = c.upper_sand_thickness_m;
  if (c.phi_sand_deg != sweep.base.phi_sand_deg)
    for (std::size_t i = 0; i < layers.size(); ++i)
      if (i != sweep.clay_layer && layers[i].value("lithology", "") == "sand")
        layers[i]["friction_angle_deg"] = c.phi_sand_deg;
  if (c.throw_m != sweep.base.throw_m) {
    doc["fault"]["throw_m"] = c.throw_m;
    if (doc.contains("snapshot_throws_m")) {
      ojson kept = ojson::array();
      for (const auto& t : doc["snapshot_throws_m"])
        if (t.get<double>() < c.throw_m) kept.push_back(t);
      kept.push_back(c.throw_m);
      doc["snapshot_throws_m"] = kept;
    }
  }
  return doc;
}

std::vector<std::string> BatchManifest::ids() const {
  std::vector<std::string> out;
  for (const auto& c : cases) out.push_back(c.id);
  return out;
}

ojson manifest_to_json(const BatchManifest& m) {
  ojson j;
  j["schema"] = "smear-calibration-batch/1";
  j["name"] = m.name;
  j["preset"] = m.preset;
  j["base_case_file"] = m.base_case_file;
  j["sweep_file"] = m.sweep_file;
  j["created"] = m.created;
  j["smear_version"] = m.smear_version;
  j["base"] = {{"phi_clay_deg", m.base.phi_clay_deg},
               {"phi_sand_deg", m.base.phi_sand_deg},
               {"clay_thickness_m", m.base.clay_thickness_m},
               {"upper_sand_thickness_m", m.base.upper_sand_thickness_m},
               {"throw_m", m.base.throw_m},
               {"seed", m.base.seed}};
  j["notes"] = m.notes;
  ojson cases = ojson::array();
  for (const auto& c : m.cases) {
    cases.push_back({{"id", c.id},
                     {"file", "cases/" + c.id + ".json"},
                     {"series", c.series},
                     {"phi_clay_deg", c.phi_clay_deg},
                     {"phi_sand_deg", c.phi_sand_deg},
                     {"clay_thickness_m", c.clay_thickness_m},
                     {"upper_sand_thickness_m", c.upper_sand_thickness_m},
                     {"throw_m", c.throw_m},
                     {"seed", c.seed},
                     {"replicate", c.replicate}});
  }
  j["cases"] = cases;
  return j;
}

BatchManifest load_manifest(const calibrate::BatchLayout& layout) {
  const std::string path = layout.manifest().string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(layout.root.string() + ": not a batch directory (no manifest.json; make one "
                     "with `smear calibrate plan SWEEP.json --out DIR`)");
  const JsonNode root = JsonNode::load_file(path);
  root.require_object();
  root.allow_only({"schema", "name", "preset", "base_case_file", "sweep_file", "created",
                   "smear_version", "base", "notes", "cases"});
  if (root.string("schema") != "smear-calibration-batch/1")
    root.at("schema").fail("is not \"smear-calibration-batch/1\"");
  BatchManifest m;
  m.name = root.string_or("name", "");
  m.preset = root.string_or("preset", "");
  m.base_case_file = root.string_or("base_case_file", "");
  m.sweep_file = root.string_or("sweep_file", "");
  m.created = root.string_or("created", "");
  m.smear_version = root.string_or("smear_version", "");
  if (auto b = root.find("base")) {
    b->allow_only({"phi_clay_deg", "phi_sand_deg", "clay_thickness_m", "upper_sand_thickness_m",
                   "throw_m", "seed"});
    m.base.phi_clay_deg = b->number("phi_clay_deg", Range::half_open(0, 90));
    m.base.phi_sand_deg = b->number("phi_sand_deg", Range::half_open(0, 90));
    m.base.clay_thickness_m = b->number("clay_thickness_m", Range::positive());
    m.base.upper_sand_thickness_m = b->number("upper_sand_thickness_m", Range::positive());
    m.base.throw_m = b->number("throw_m", Range::positive());
    m.base.seed = static_cast<std::uint64_t>(b->integer_or("seed", 1, 0, (1LL << 53)));
  }
  if (auto n = root.find("notes"))
    for (const auto& e : n->elements()) m.notes.push_back(e.as_string());
  std::set<std::string> seen;
  for (const auto& e : root.array("cases", 1)) {
    e.require_object();
    e.allow_only({"id", "file", "series", "phi_clay_deg", "phi_sand_deg", "clay_thickness_m",
                  "upper_sand_thickness_m", "throw_m", "seed", "replicate"});
    calibrate::PlannedCase c;
    c.id = e.string("id");
    if (c.id.empty() || c.id.find_first_of("/\\ \t\n") != std::string::npos || c.id[0] == '.')
      e.at("id").fail("\"" + c.id + "\" is not a file-name-safe id");
    if (!seen.insert(c.id).second) e.at("id").fail("\"" + c.id + "\" appears twice");
    if (auto s = e.find("series"))
      for (const auto& x : s->elements()) c.series.push_back(x.as_string());
    c.phi_clay_deg = e.number("phi_clay_deg", Range::half_open(0, 90));
    c.phi_sand_deg = e.number("phi_sand_deg", Range::half_open(0, 90));
    c.clay_thickness_m = e.number("clay_thickness_m", Range::positive());
    c.upper_sand_thickness_m = e.number_or("upper_sand_thickness_m", 0.0, Range::non_negative());
    c.throw_m = e.number("throw_m", Range::positive());
    c.seed = static_cast<std::uint64_t>(e.integer_or("seed", 1, 0, (1LL << 53)));
    c.replicate = static_cast<int>(e.integer_or("replicate", 0, 0, 1000));
    m.cases.push_back(std::move(c));
  }
  return m;
}

std::string make_sbatch(const BatchManifest& m, const calibrate::BatchLayout& layout,
                        const std::string& smear_exe, const SlurmSettings& slurm) {
  fs::path root_path = fs::absolute(layout.root).lexically_normal();
  // "--out BATCH/" keeps its trailing separator through lexically_normal: BATCH//submit.sbatch
  if (!root_path.has_filename() && root_path != root_path.root_path()) root_path = root_path.parent_path();
  const std::string root = root_path.string();
  auto quote = [](const std::string& s) {
    std::string out = "'";
    for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return out + "'";
  };
  std::ostringstream os;
  os << "#!/bin/bash\n"
     << "# Slurm array job written by `smear calibrate plan` (batch \"" << m.name << "\", "
     << m.cases.size() << " cases).\n"
     << "# Array task i runs `smear sdem run` for case i of manifest.json; each run writes\n"
     << "# runs/<id>/result.json. Submit with:  sbatch " << quote(root + "/submit.sbatch") << "\n"
     << "# A task whose result exists exits at once, so resubmitting redoes only what is missing.\n"
     << "# Then fit:  smear calibrate fit " << quote(root) << " --out calibration.json\n"
     << "#SBATCH --job-name=smear-" << m.name << "\n"
     << "#SBATCH --array=0-" << (m.cases.size() - 1);
  if (slurm.max_parallel > 0) os << "%" << slurm.max_parallel;
  os << "\n#SBATCH --output=" << root << "/logs/slurm-%A_%a.out\n"
     << "#SBATCH --cpus-per-task=" << slurm.cpus_per_task << "\n"
     << "#SBATCH --ntasks=1\n"
     << "#SBATCH --time=" << slurm.time << "\n";
  if (!slurm.partition.empty()) os << "#SBATCH --partition=" << slurm.partition << "\n";
  if (!slurm.mem.empty()) os << "#SBATCH --mem=" << slurm.mem << "\n";
  os << "set -euo pipefail\n"
     // the default through a quoted variable: a path with a space, quote or $ broke the line
     << "SMEAR_DEFAULT=" << quote(smear_exe) << "\n"
     << "SMEAR=\"${SMEAR:-$SMEAR_DEFAULT}\"\n"
     << "BATCH=" << quote(root) << "\n"
     << "ids=(";
  for (std::size_t i = 0; i < m.cases.size(); ++i) os << (i ? " " : "") << quote(m.cases[i].id);
  os << ")\n"
     << "id=\"${ids[$SLURM_ARRAY_TASK_ID]}\"\n"
     << "if [ -f \"$BATCH/runs/$id/result.json\" ]; then echo \"$id: result exists\"; exit 0; fi\n"
     << "mkdir -p \"$BATCH/runs\" \"$BATCH/logs\"\n"
     << "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n"
     << "echo \"$id: start $(date -u +%FT%TZ) on $(hostname)\"\n"
     << "exec \"$SMEAR\" sdem run \"$BATCH/cases/$id.json\" --out \"$BATCH/runs/$id\" --resume\n";
  return os.str();
}

LoadedResult load_result_file(const std::string& path, const std::string& id) {
  const JsonNode root = JsonNode::load_file(path);
  root.require_object();  // result.json may carry more keys than the fit reads (docs/sdem-cases.md, result.json)
  LoadedResult r;
  calibrate::SmearCase& c = r.smear_case;
  c.id = id;
  r.status = root.string_or("smear_status", "ok");
  r.message = root.string_or("smear_message", "");
  if (r.status != "ok") {
    r.usable = false;
    return r;
  }
  c.phi_clay_deg = root.number("phi_clay_deg", kAngleDeg);
  c.phi_sand_deg = root.number("phi_sand_deg", kAngleDeg);
  c.clay_thickness_m = root.number("clay_thickness_m", kClayThicknessM);
  c.fault_trace_length_m = root.number("fault_trace_length_m", kTraceLengthM);
  c.smear_thickness_mean_m = root.number("smear_thickness_mean_m", kSmearThicknessM);
  if (const std::string why = smear_below_floor(c.smear_thickness_mean_m); !why.empty())
    root.at("smear_thickness_mean_m").fail(why);
  r.throw_m = root.number_or("throw_m", 0.0, Range::non_negative());
  if (root.has("fault_trace_coverage"))
    r.trace_coverage = root.number("fault_trace_coverage", Range::closed(0, 1));
  if (auto in = root.find("input"); in && in->is_object()) {
    if (auto f = in->find("fault"); f && f->is_object() && f->has("dip_deg"))
      r.dip_deg = f->number("dip_deg", Range::closed(20, 90));  // as CASE.json allows (sdem_case.cpp)
    // d̄ of the run, from its particle size distribution (for the grain-floor fit)
    if (auto pa = in->find("particles"); pa && pa->is_object() && pa->has("radius_min_m") &&
                                          pa->has("radius_max_m")) {
      const double rmin = pa->number("radius_min_m", Range::open_closed(0, 0.5 * kGrainDiameterM.hi));
      const double rmax = pa->number("radius_max_m", Range::closed(rmin, 0.5 * kGrainDiameterM.hi));
      const auto d = sdem::size_distribution_from_string(
          pa->choice_or("size_distribution", "inverse_square", {"inverse_square", "uniform"}));
      c.grain_diameter_m = 2.0 * sdem::mean_radius_m(d, rmin, rmax);
    }
  }
  r.continuous = root.boolean_or("continuous", false);
  // a profile that is not an array is an error, not a profile to drop (helper qa)
  if (auto prof = root.find("profile")) {
    calibrate::SmearProfile p;
    p.id = id;
    p.clay_thickness_m = c.clay_thickness_m;
    p.fault_trace_length_m = c.fault_trace_length_m;
    for (const auto& e : prof->elements()) {
      e.require_object();
      p.points.push_back({e.number("d_over_lf", Range::closed(0, 1)),
                          e.number("thickness_m", Range::non_negative())});
    }
    if (!p.points.empty()) r.profile = std::move(p);
  }
  return r;
}

namespace {

/// The fields of one CSV line; *open_quote says whether a quoted field was still open at the
/// end of the line (a line break inside a field, which this reader does not take).
std::vector<std::string> split_csv_line(const std::string& line, bool* open_quote) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  *open_quote = quoted;
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t\r");
    const auto e = s.find_last_not_of(" \t\r");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

/// A CSV table as people and spreadsheets write it: blank lines and lines starting with '#'
/// skipped, a UTF-8 BOM allowed, then a header and one record per line. Every error names
/// the file, the row, the physical line and the column.
class CsvTable {
  static constexpr const char* kOpenQuote =
      "a quoted field is not closed on this line (a field may not hold a line break; "
      "close the quote, or remove the break)";

 public:
  /// Opens `path` and reads its header; `header_hint` lists the columns an empty file needs.
  CsvTable(const std::string& path, const std::string& header_hint) : path_(path) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
      throw InputError(path + ": is a directory, not a CSV file (give the table's file)");
    in_.str(read_input_text(path, "CSV"));  // bounded, NUL refused (helper qa)
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      if (line_no_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
      if (skipped(line)) continue;
      bool open_quote = false;
      header_ = split_csv_line(line, &open_quote);
      if (open_quote) throw InputError(path + ": line " + std::to_string(line_no_) + ": " + kOpenQuote);
      break;
    }
    if (header_.empty())
      throw InputError(path + ": empty file (expected a header line with " + header_hint + ")");
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (header_[i].empty()) continue;
      if (!column_.emplace(header_[i], i).second)
        throw InputError(path + ": line " + std::to_string(line_no_) + ": column \"" + header_[i] +
                         "\" appears twice in the header");
    }
    header_line_ = line_no_;
  }
  bool has(const std::string& name) const { return column_.count(name) != 0; }
  /// Throws, naming every missing one, unless the header has all of `names`.
  void require_columns(const std::vector<std::string>& names, const std::string& header_hint) const {
    std::string missing;
    for (const auto& r : names)
      if (!has(r)) missing += (missing.empty() ? "" : ", ") + r;
    if (!missing.empty())
      throw InputError(path_ + ": line " + std::to_string(header_line_) + ": missing column(s) " +
                       missing + " (the header needs " + header_hint + ")");
  }
  /// Throws `why` as an error of the header line.
  [[noreturn]] void fail_header(const std::string& why) const {
    throw InputError(path_ + ": line " + std::to_string(header_line_) + ": " + why);
  }
  /// Moves to the next record; false at the end of the file.
  bool next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      if (skipped(line)) continue;
      ++row_;
      bool open_quote = false;
      cells_ = split_csv_line(line, &open_quote);
      where_ = path_ + ": row " + std::to_string(row_) + " (line " + std::to_string(line_no_) + ")";
      if (open_quote) throw InputError(where_ + ": " + kOpenQuote);
      if (cells_.size() != header_.size())
        throw InputError(where_ + ": " + std::to_string(cells_.size()) + " fields, the header has " +
                         std::to_string(header_.size()));
      return true;
    }
    return false;
  }
  std::size_t row() const { return row_; }
  const std::string& where() const { return where_; }
  const std::string& text(const std::string& name) const { return cells_[column_.at(name)]; }
  /// The cell of column `name` as a decimal number in `range` [unit].
  double number(const std::string& name, const Range& range, const char* unit) const {
    const std::string& cell = text(name);
    const std::string at = where_ + ", column " + name + ": ";
    if (cell.empty()) throw InputError(at + "empty (a number is required)");
    // Decimal only, as written by people and spreadsheets: std::stod also took hexadecimal
    // ("0x1p-4") and called a subnormal like 5e-324 "not a number" (helper qa).
    std::string_view digits(cell);
    while (!digits.empty() && (digits.front() == ' ' || digits.front() == '\t')) digits.remove_prefix(1);
    while (!digits.empty() && (digits.back() == ' ' || digits.back() == '\t')) digits.remove_suffix(1);
    if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || end != digits.data() + digits.size() ||
        (ec != std::errc() && ec != std::errc::result_out_of_range))
      throw InputError(at + "\"" + cell + "\" is not a number");
    if (ec == std::errc::result_out_of_range)
      throw InputError(at + "\"" + cell +
                       "\" is out of the range of a double (magnitude above 1.8e308, or a "
                       "nonzero value below 4.9e-324)");
    if (!std::isfinite(v)) throw InputError(at + "\"" + cell + "\" is not a finite number");
    if (!range.contains(v))
      throw InputError(at + std::string(digits) + " is outside " + range.describe() +
                       (*unit ? std::string(" ") + unit : std::string()));
    return v;
  }

 private:
  static bool skipped(const std::string& line) {
    const auto first = line.find_first_not_of(" \t\r");
    return first == std::string::npos || line[first] == '#';
  }
  std::string path_;
  std::istringstream in_;
  std::vector<std::string> header_, cells_;
  std::map<std::string, std::size_t> column_;
  std::size_t line_no_ = 0, header_line_ = 0, row_ = 0;
  std::string where_;
};

/// A double as the shortest text that reads back to the same double (0.2, not
/// 0.20000000000000001).
std::string exact(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

/// Quotes a CSV field when it needs it: a comma, quote or line break inside, or a leading
/// '#' (the reader would skip the line as a comment) or blank (it trims unquoted fields).
std::string csv_field(const std::string& s) {
  const bool plain = s.find_first_of(",\"\n\r") == std::string::npos &&
                     (s.empty() || (s.front() != '#' && s.front() != ' ' && s.front() != '\t' &&
                                    s.back() != ' ' && s.back() != '\t'));
  if (plain) return s;
  std::string q = "\"";
  for (const char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

const char* const kCasesHeaderHint =
    "phi_clay_deg, phi_sand_deg, clay_thickness_m, fault_trace_length_m, smear_thickness_mean_m";
const char* const kProfilesHeaderHint =
    "id, clay_thickness_m, fault_trace_length_m, d_over_lf, thickness_m";

}  // namespace

std::vector<calibrate::SmearCase> load_cases_csv(const std::string& path,
                                                 bool grain_diameter_required) {
  CsvTable table(path, kCasesHeaderHint);
  table.require_columns({"phi_clay_deg", "phi_sand_deg", "clay_thickness_m", "fault_trace_length_m",
                         "smear_thickness_mean_m"},
                        kCasesHeaderHint);
  if (grain_diameter_required && !table.has("grain_diameter_m"))
    table.fail_header("missing column grain_diameter_m (--grain-floor needs the mean particle "
                      "diameter of every case, in m, in (0, 1])");
  // --grain-floor divides by nothing but needs a grain: checked here, where the row is known
  const Range grain_range = grain_diameter_required ? Range::open_closed(0, kGrainDiameterM.hi)
                                                    : kGrainDiameterM;
  std::vector<calibrate::SmearCase> cases;
  while (table.next()) {
    calibrate::SmearCase c;
    c.phi_clay_deg = table.number("phi_clay_deg", kAngleDeg, "deg");
    c.phi_sand_deg = table.number("phi_sand_deg", kAngleDeg, "deg");
    c.clay_thickness_m = table.number("clay_thickness_m", kClayThicknessM, "m");
    c.fault_trace_length_m = table.number("fault_trace_length_m", kTraceLengthM, "m");
    c.smear_thickness_mean_m = table.number("smear_thickness_mean_m", kSmearThicknessM, "m");
    if (const std::string why = smear_below_floor(c.smear_thickness_mean_m); !why.empty())
      throw InputError(table.where() + ", column smear_thickness_mean_m: " + why);
    if (table.has("grain_diameter_m"))
      c.grain_diameter_m = table.number("grain_diameter_m", grain_range, "m");
    c.id = table.has("id") ? table.text("id") : "row" + std::to_string(table.row());
    cases.push_back(std::move(c));
  }
  if (cases.empty()) throw InputError(path + ": no data rows after the header");
  return cases;
}

std::vector<calibrate::SmearProfile> load_profiles_csv(const std::string& path) {
  CsvTable table(path, kProfilesHeaderHint);
  table.require_columns({"id", "clay_thickness_m", "fault_trace_length_m", "d_over_lf", "thickness_m"},
                        kProfilesHeaderHint);
  std::vector<calibrate::SmearProfile> profiles;
  std::map<std::string, std::size_t> index;  // id -> position in profiles
  while (table.next()) {
    const std::string& id = table.text("id");
    if (id.empty()) throw InputError(table.where() + ", column id: empty (each station names its profile)");
    const double tc = table.number("clay_thickness_m", kClayThicknessM, "m");
    const double lf = table.number("fault_trace_length_m", kTraceLengthM, "m");
    const double s = table.number("d_over_lf", Range::closed(0, 1), "");
    const double t = table.number("thickness_m", kSmearThicknessM, "m");
    auto [it, fresh] = index.emplace(id, profiles.size());
    if (fresh) {
      calibrate::SmearProfile p;
      p.id = id;
      p.clay_thickness_m = tc;
      p.fault_trace_length_m = lf;
      profiles.push_back(std::move(p));
    }
    calibrate::SmearProfile& p = profiles[it->second];
    if (tc != p.clay_thickness_m || lf != p.fault_trace_length_m)
      throw InputError(table.where() + ": profile \"" + id + "\" has clay_thickness_m " + exact(tc) +
                       " and fault_trace_length_m " + exact(lf) + " here, but " +
                       exact(p.clay_thickness_m) + " and " + exact(p.fault_trace_length_m) +
                       " on its first station (one Tc and Lf per profile)");
    p.points.push_back({s, t});
  }
  if (profiles.empty()) throw InputError(path + ": no data rows after the header");
  return profiles;
}

namespace {
/// Appends `comments` as '#' lines, each line of each (a --note may hold line breaks,
/// which would otherwise start records of their own; review).
void append_comments(std::string& out, const std::vector<std::string>& comments) {
  for (const auto& c : comments) {
    std::size_t from = 0;
    while (true) {
      const std::size_t to = c.find_first_of("\r\n", from);
      out.append("# ").append(c, from, to == std::string::npos ? std::string::npos : to - from).append("\n");
      if (to == std::string::npos) break;
      from = to + 1;
      if (c[to] == '\r' && from < c.size() && c[from] == '\n') ++from;
    }
  }
}

/// Appends one record: the fields, comma-separated, and a newline.
void append_record(std::string& out, std::initializer_list<std::string> fields) {
  bool first = true;
  for (const auto& f : fields) {
    if (!first) out += ',';
    out += f;
    first = false;
  }
  out += '\n';
}
}  // namespace

std::string cases_to_csv(const std::vector<calibrate::SmearCase>& cases,
                         const std::vector<double>* measured_lf,
                         const std::vector<std::string>& comments) {
  std::string out;
  append_comments(out, comments);
  out += "id,phi_clay_deg,phi_sand_deg,clay_thickness_m,fault_trace_length_m,smear_thickness_mean_m";
  if (measured_lf) out += ",fault_trace_length_measured_m";
  out += ",grain_diameter_m\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    if (measured_lf)
      append_record(out, {csv_field(c.id), exact(c.phi_clay_deg), exact(c.phi_sand_deg),
                          exact(c.clay_thickness_m), exact(c.fault_trace_length_m),
                          exact(c.smear_thickness_mean_m), exact((*measured_lf)[i]),
                          exact(c.grain_diameter_m)});
    else
      append_record(out, {csv_field(c.id), exact(c.phi_clay_deg), exact(c.phi_sand_deg),
                          exact(c.clay_thickness_m), exact(c.fault_trace_length_m),
                          exact(c.smear_thickness_mean_m), exact(c.grain_diameter_m)});
  }
  return out;
}

std::string profiles_to_csv(const std::vector<calibrate::SmearProfile>& profiles,
                            const std::vector<std::string>& comments) {
  std::string out;
  append_comments(out, comments);
  out += "id,clay_thickness_m,fault_trace_length_m,d_over_lf,thickness_m\n";
  for (const auto& p : profiles)
    for (const auto& pt : p.points)
      append_record(out, {csv_field(p.id), exact(p.clay_thickness_m), exact(p.fault_trace_length_m),
                          exact(pt.d_over_lf), exact(pt.thickness_m)});
  return out;
}

calibrate::FrictionMap load_friction_map(const std::string& path) {
  return load_friction_map(JsonNode::load_file(path));
}

calibrate::FrictionMap load_friction_map(const JsonNode& root) {
  root.require_object();
  root.allow_only({"source", "description", "points"});
  calibrate::FrictionMap m;
  m.source = root.string_or("source", root.file());
  const auto points = root.array("points", 1);
  for (const auto& p : points) {
    p.require_object();
    p.allow_only({"assigned_deg", "measured_deg", "note"});
    m.assigned_deg.push_back(p.number("assigned_deg", Range::half_open(0, 90)));
    m.measured_deg.push_back(p.number("measured_deg", Range::half_open(0, 90)));
    if (m.assigned_deg.size() > 1 && !(m.assigned_deg.back() > m.assigned_deg[m.assigned_deg.size() - 2]))
      p.at("assigned_deg").fail("assigned angles must increase");
  }
  return m;
}

ojson calibration_to_json(const calibrate::FitSummary& k_fit,
                          const std::vector<calibrate::SmearCase>& cases,
                          const std::vector<calibrate::SmearCase>* assigned,
                          const std::vector<double>* measured_lf,
                          const calibrate::FitSummary* csp_fit,
                          const calibrate::FitOptions& options, ojson provenance) {
  ojson j;
  j["schema"] = "smear-calibration/1";
  j["k"] = k_fit.k;
  if (k_fit.has_interval) j["k_ci95"] = {k_fit.k_ci95[0], k_fit.k_ci95[1]};
  if (std::isfinite(k_fit.r2)) j["r2"] = k_fit.r2;  // absent when undefined (provenance.fit.warnings)
  j["rmse"] = k_fit.rmse;
  j["n_cases"] = k_fit.n_cases;
  if (k_fit.grain_floor) {
    j["grain_floor_diameters"] = k_fit.floor_diameters;
    if (k_fit.has_interval)
      j["grain_floor_diameters_ci95"] = {k_fit.floor_ci95[0], k_fit.floor_ci95[1]};
  }
  ojson list = ojson::array();
  for (std::size_t i = 0; i < cases.size() && i < k_fit.residuals.size(); ++i) {
    const auto& c = cases[i];
    const auto& r = k_fit.residuals[i];
    list.push_back({{"id", c.id},
                    {"phi_clay_deg", c.phi_clay_deg},
                    {"phi_sand_deg", c.phi_sand_deg},
                    {"clay_thickness_m", c.clay_thickness_m},
                    {"fault_trace_length_m", c.fault_trace_length_m},
                    {"eq5_regressor_m", r.regressor_m},
                    {"smear_thickness_mean_m", r.measured_m},
                    {"predicted_m", r.predicted_m},
                    {"residual_m", r.residual_m}});
    if (k_fit.grain_floor) {
      list.back()["grain_diameter_m"] = c.grain_diameter_m;
      list.back()["grain_floor_m"] = r.floor_m;
    }
    if (measured_lf && i < measured_lf->size())
      list.back()["fault_trace_length_measured_m"] = (*measured_lf)[i];
    if (assigned && i < assigned->size()) {
      list.back()["phi_clay_assigned_deg"] = (*assigned)[i].phi_clay_deg;
      list.back()["phi_sand_assigned_deg"] = (*assigned)[i].phi_sand_deg;
    }
  }
  j["cases"] = list;
  if (csp_fit && csp_fit->ok()) {
    j["csp_c"] = csp_fit->k;
    if (csp_fit->has_interval) j["csp_c_ci95"] = {csp_fit->k_ci95[0], csp_fit->k_ci95[1]};
  }
  std::ostringstream method;
  if (k_fit.grain_floor)
    method << "least squares of T_cs = k*[cot(theta_c) - cot(theta_s)]*Tc^2/Lf + f*d "
              "(Egholm et al. 2008, Eq. 5, theta = 45 + phi/2 by Eq. 3, plus a grain floor: f "
              "mean particle diameters d of each run; docs/calibration.md) with NLopt "
           << options.algorithm << ", k >= 0, f >= 0; predictions use k alone (d is negligible "
              "at field scale); "
           << (k_fit.has_interval ? "k_ci95, grain_floor_diameters_ci95: percentile bootstrap over cases, " : "");
  else
    method << "least squares through the origin of T_cs = k*[cot(theta_c) - cot(theta_s)]*Tc^2/Lf "
              "(Egholm et al. 2008, Eq. 5; theta = 45 + phi/2, Eq. 3) with NLopt "
           << options.algorithm << "; "
           << (k_fit.has_interval ? "k_ci95: percentile bootstrap over cases, " : "");
  if (k_fit.has_interval)
    method << k_fit.bootstrap_samples << " resamples, GSL mt19937 seed " << options.seed;
  else
    method << "no confidence interval ("
           << (options.bootstrap_samples == 0 ? "--bootstrap 0" : "see provenance.fit.warnings") << ")";
  if (csp_fit && csp_fit->ok())
    method << "; csp_c: least squares of profile thickness = c*Tc^2*(1/d_fw + 1/d_hw) (Eq. 1 from "
              "both cutoffs, d capped at Tc/2), "
           << (csp_fit->has_interval ? "bootstrap over stations" : "no interval");
  j["method"] = method.str();
  ojson fit = {{"status", calibrate::to_string(k_fit.status)},
               {"algorithm", k_fit.algorithm},
               {"optimizer_result", k_fit.optimizer_result},
               {"k_closed_form", k_fit.k_closed_form},
               {"model", k_fit.model},
               {"k_bootstrap_sd", k_fit.k_bootstrap_sd},
               {"bootstrap_samples", k_fit.bootstrap_samples},
               {"seed", options.seed},
               {"confidence", options.confidence},
               {"evaluations", k_fit.evaluations},
               {"bootstrap_evaluations", k_fit.bootstrap_evaluations},
               {"cases_with_zero_volume", k_fit.n_zero_regressor},
               {"timings_s",
                {{"fit", k_fit.timings.fit_s},
                 {"bootstrap", k_fit.timings.bootstrap_s},
                 {"total", k_fit.timings.total_s}}}};
  if (!k_fit.message.empty()) fit["note"] = k_fit.message;
  if (!k_fit.warnings.empty()) fit["warnings"] = k_fit.warnings;
  provenance["fit"] = fit;
  if (csp_fit) {
    ojson csp = {{"status", calibrate::to_string(csp_fit->status)},
                 {"stations", csp_fit->n_cases}};
    if (csp_fit->ok()) {
      csp["r2"] = std::isfinite(csp_fit->r2) ? ojson(csp_fit->r2) : ojson(nullptr);
      csp["rmse_m"] = csp_fit->rmse;
      if (!csp_fit->warnings.empty()) csp["warnings"] = csp_fit->warnings;
    } else {
      csp["message"] = csp_fit->message;
    }
    provenance["csp_fit"] = csp;
  }
  j["provenance"] = provenance;
  return j;
}

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace smear::cli
