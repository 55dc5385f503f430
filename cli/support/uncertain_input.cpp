#include "support/uncertain_input.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace smear::cli {
namespace {

using analytic::Distribution;
using analytic::DistributionKind;
using analytic::FaultField;
using analytic::FieldTarget;
using analytic::LayerField;
using analytic::Side;


std::string percent(double p) {
  std::ostringstream os;
  os.precision(3);
  os << 100.0 * p << " %";
  return os.str();
}

const char* kKnownDistributions =
    "normal, truncated_normal, uniform, triangular, beta, lognormal";

/// Finite parameter `key` of a distribution object.
double parameter(const JsonNode& node, const std::string& key) {
  return node.number(key, Range::any());
}

/// Throws naming `node` unless `value` lies inside the field's range.
void require_inside(const JsonNode& node, const std::string& what, double value,
                    const Range& range) {
  if (!range.contains(value)) {
    node.fail(what + " " + format_value(value) + " is outside the field's allowed range " +
              range.describe());
  }
}

}  // namespace

Distribution read_distribution(const JsonNode& node, const Range& range,
                               std::vector<std::string>* notes) {
  if (node.is_number()) return Distribution::constant(node.as_number(range));
  if (!node.is_object()) {
    node.fail("expected a number or a distribution object such as {\"dist\": \"uniform\", "
              "\"min\": 8, \"max\": 12}, got " +
              std::string(node.raw().is_string() ? "a string" : node.raw().type_name()));
  }
  const JsonNode dist_node = node.at("dist");
  const std::string name = dist_node.as_string();
  DistributionKind kind;
  if (!analytic::distribution_kind_from_string(name, kind)) {
    dist_node.fail("unknown distribution \"" + name + "\" (known: " + kKnownDistributions + ")");
  }
  Distribution d = Distribution::constant(0.0);
  try {
    switch (kind) {
      case DistributionKind::normal:
        node.allow_only({"dist", "mean", "sigma"});
        d = Distribution::normal(parameter(node, "mean"), parameter(node, "sigma"));
        break;
      case DistributionKind::truncated_normal:
        node.allow_only({"dist", "mean", "sigma", "min", "max"});
        d = Distribution::truncated_normal(parameter(node, "mean"), parameter(node, "sigma"),
                                           parameter(node, "min"), parameter(node, "max"));
        break;
      case DistributionKind::uniform:
        node.allow_only({"dist", "min", "max"});
        d = Distribution::uniform(parameter(node, "min"), parameter(node, "max"));
        break;
      case DistributionKind::triangular:
        node.allow_only({"dist", "min", "mode", "max"});
        d = Distribution::triangular(parameter(node, "min"), parameter(node, "mode"),
                                     parameter(node, "max"));
        break;
      case DistributionKind::beta:
        node.allow_only({"dist", "alpha", "beta", "min", "max"});
        d = Distribution::beta(parameter(node, "alpha"), parameter(node, "beta"),
                               parameter(node, "min"), parameter(node, "max"));
        break;
      case DistributionKind::lognormal:
        node.allow_only({"dist", "mu", "sigma"});
        d = Distribution::lognormal(parameter(node, "mu"), parameter(node, "sigma"));
        break;
    }
  } catch (const std::invalid_argument& e) {
    // The factory's message names the parameter: "sigma: -1 must be >= 0",
    // "min 3 is greater than max 2", ...
    // The message's first word is the parameter it is about: report it at that key.
    const std::string msg = e.what();
    const std::string key = msg.substr(0, msg.find_first_of(": "));
    if (!key.empty() && node.has(key)) {
      node.at(key).fail(msg.size() > key.size() && msg[key.size()] == ':'
                            ? msg.substr(key.size() + 2)
                            : msg);
    }
    node.fail(name + ": " + msg);
  }

  if (d.is_constant()) {
    require_inside(node, name + " of zero width: the value", d.constant_value(), range);
    return Distribution::constant(d.constant_value());
  }
  const bool unbounded = kind == DistributionKind::normal || kind == DistributionKind::lognormal;
  if (!unbounded) {
    require_inside(node.at("min"), "min", d.lower(), range);
    require_inside(node.at("max"), "max", d.upper(), range);
    return d;
  }
  // normal / lognormal: cut the tails to the range when little probability lies outside.
  const double lo = range.lo_open ? std::nextafter(range.lo, std::numeric_limits<double>::infinity())
                                  : range.lo;
  const double hi = range.hi_open ? std::nextafter(range.hi, -std::numeric_limits<double>::infinity())
                                  : range.hi;
  if (d.lower() >= lo && d.upper() <= hi) return d;
  const double outside = 1.0 - d.probability_within(lo, hi);
  if (outside > kMaxTailCutProbability) {
    node.fail(percent(outside) + " of " + d.describe() + " lies outside the field's allowed range " +
              range.describe() + "; at most " + percent(kMaxTailCutProbability) +
              " may be cut off. Give a truncated_normal with min and max inside the range, or "
              "a bounded distribution (uniform, triangular, beta)");
  }
  try {
    d = d.truncated_to(lo, hi);
  } catch (const std::invalid_argument& e) {
    node.fail(std::string("cannot cut ") + d.describe() + " to " + range.describe() + ": " + e.what());
  }
  if (notes && outside > 1e-6) {
    notes->push_back(node.file() + ": " + node.path() + ": " + name + " cut to the allowed range " +
                     range.describe() + " (" + percent(outside) +
                     " of its probability lay outside); samples follow the renormalised "
                     "distribution, mean " + format_value(d.mean()));
  }
  return d;
}

const NumberReader& deterministic_number_reader() {
  static const NumberReader reader = [](const JsonNode& node, const Range& range) {
    if (node.is_object() && node.has("dist")) {
      node.fail("a distribution is only read in the probabilistic mode of smear predict "
                "(--samples N, optionally --seed S); elsewhere give a plain number");
    }
    return node.as_number(range);
  };
  return reader;
}

namespace {

/// The inputs met while loading, by file and JSON path, in the order they were read.
struct Registry {
  std::vector<analytic::UncertainInput> inputs;
  std::unordered_map<std::string, std::size_t> index;  // "file\npath" -> inputs[i]
  std::vector<std::string> notes;

  static std::string key(const JsonNode& node) { return node.file() + "\n" + node.path(); }
};

/// Reads numbers and distributions; for a registered non-constant input returns values[i].
/// With `registry_to_fill`, registers every non-constant input first met (values then unused:
/// the mean is returned).
class ProbabilisticReader {
 public:
  ProbabilisticReader(Registry& registry, bool fill) : registry_(registry), fill_(fill) {}
  const std::vector<double>* values = nullptr;

  double operator()(const JsonNode& node, const Range& range) {
    if (node.is_number()) return node.as_number(range);
    const std::string k = Registry::key(node);
    auto it = registry_.index.find(k);
    if (it == registry_.index.end()) {
      const Distribution d = read_distribution(node, range, fill_ ? &registry_.notes : nullptr);
      if (d.is_constant()) return d.constant_value();
      if (!fill_) {
        throw std::logic_error("uncertain input " + k + " was not met while loading the base case");
      }
      registry_.index.emplace(k, registry_.inputs.size());
      registry_.inputs.push_back({node.file() + ": " + node.path(), d, {}});
      return d.mean();
    }
    if (values) return (*values)[it->second];
    return registry_.inputs[it->second].distribution.mean();
  }

 private:
  Registry& registry_;
  bool fill_;
};

struct Loaded {
  analytic::Stratigraphy strat;
  analytic::Fault fault;
};

Loaded load_with(const JsonNode& strat_root, const JsonNode& fault_root, ProbabilisticReader& r) {
  const NumberReader read = [&r](const JsonNode& n, const Range& range) { return r(n, range); };
  Loaded out;
  out.strat = load_stratigraphy(strat_root, read);
  out.fault = load_fault(fault_root, read);
  return out;
}

/// Every numeric field of the model (both walls' layers, the fault).
std::vector<FieldTarget> all_fields(const analytic::Stratigraphy& s) {
  std::vector<FieldTarget> out;
  for (Side side : {Side::footwall, Side::hanging_wall}) {
    const auto& layers = side == Side::footwall ? s.footwall : s.hanging_wall;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      for (LayerField f : {LayerField::thickness_m, LayerField::friction_angle_deg,
                           LayerField::cohesion_pa, LayerField::vshale}) {
        out.push_back(FieldTarget::of_layer(side, i, f));
      }
    }
  }
  for (FaultField f : {FaultField::throw_m, FaultField::dip_deg, FaultField::depth_top_m,
                       FaultField::max_burial_m, FaultField::ssf_critical,
                       FaultField::water_density_kg_m3, FaultField::hydrocarbon_density_kg_m3}) {
    out.push_back(FieldTarget::fault(f));
  }
  return out;
}

bool same_value(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// Everything that is not one of the numeric fields must be unchanged by a perturbation.
bool same_structure(const Loaded& a, const Loaded& b) {
  auto same_layers = [](const std::vector<analytic::Layer>& x, const std::vector<analytic::Layer>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].name != y[i].name || x[i].lithology != y[i].lithology) return false;
    }
    return true;
  };
  return same_layers(a.strat.footwall, b.strat.footwall) &&
         same_layers(a.strat.hanging_wall, b.strat.hanging_wall) &&
         a.strat.input_notes == b.strat.input_notes && a.fault.stations == b.fault.stations;
}

/// The fields input `j` sets, found by loading with input j moved away from its mean to two
/// other values of its support: every field that changes must take exactly that value. Returns
/// false when the loaders derive something from the input (the fast path does not apply) or
/// reject the moved value.
bool find_targets(const JsonNode& strat_root, const JsonNode& fault_root, Registry& registry,
                  const Loaded& base, const std::vector<FieldTarget>& fields, std::size_t j,
                  std::vector<FieldTarget>& targets) {
  const Distribution& d = registry.inputs[j].distribution;
  std::vector<double> values(registry.inputs.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = registry.inputs[i].distribution.mean();
  ProbabilisticReader reader(registry, false);
  reader.values = &values;
  bool first = true;
  for (double p : {0.1, 0.9}) {
    const double v = d.quantile(p);
    if (v == values[j]) continue;
    std::vector<double> moved = values;
    moved[j] = v;
    reader.values = &moved;
    Loaded l;
    try {
      l = load_with(strat_root, fault_root, reader);
    } catch (const InputError&) {
      return false;
    }
    if (!same_structure(base, l)) return false;
    std::vector<FieldTarget> changed;
    for (const auto& f : fields) {
      const double before = get_field(base.strat, base.fault, f);
      const double after = get_field(l.strat, l.fault, f);
      if (same_value(before, after)) continue;
      if (after != v) return false;  // derived, not copied
      changed.push_back(f);
    }
    if (first) {
      targets = changed;
      first = false;
    } else if (changed.size() != targets.size()) {
      return false;
    } else {
      for (std::size_t i = 0; i < changed.size(); ++i) {
        if (changed[i].describe() != targets[i].describe()) return false;
      }
    }
  }
  return !first;
}

/// The one cross-field rule of load_fault (hydrocarbon density < water density) must hold
/// for every sample, and is checked on the distributions' supports before any is drawn (the
/// reload path used to find a breach only in the sample that drew it). The density inputs
/// are found by their place in the fault file, so the check does not depend on the targets.
void check_density_supports(const Registry& registry, const JsonNode& fault_root,
                            const analytic::Fault& base_fault) {
  double water_lo = base_fault.water_density_kg_m3, hc_hi = base_fault.hydrocarbon_density_kg_m3;
  std::string labels;
  auto input_at = [&](const char* key) -> const analytic::UncertainInput* {
    const auto node = fault_root.find(key);
    if (!node) return nullptr;
    const auto it = registry.index.find(Registry::key(*node));
    return it == registry.index.end() ? nullptr : &registry.inputs[it->second];
  };
  if (const auto* in = input_at("water_density_kg_m3")) {
    water_lo = in->distribution.lower();
    labels = in->label;
  }
  if (const auto* in = input_at("hydrocarbon_density_kg_m3")) {
    hc_hi = in->distribution.upper();
    labels += (labels.empty() ? "" : ", ") + in->label;
  }
  if (labels.empty()) return;  // both fixed: load_fault checked them
  if (!(hc_hi < water_lo)) {
    throw InputError(labels + ": the hydrocarbon density may reach " + format_value(hc_hi) +
                     " kg/m3 and the water density fall to " + format_value(water_lo) +
                     " kg/m3: their distributions must not overlap (a column needs buoyancy; a "
                     "normal or lognormal reaches the ends of the field's range, [500, 2000] "
                     "kg/m3 for water, (0, 2000] for hydrocarbon: bound it with a "
                     "truncated_normal's min and max)");
  }
}

}  // namespace

UncertainModel load_uncertain_model(const JsonNode& strat_root, const JsonNode& fault_root,
                                    bool force_reload) {
  auto registry = std::make_shared<Registry>();
  ProbabilisticReader fill(*registry, true);
  Loaded base = load_with(strat_root, fault_root, fill);

  UncertainModel m;
  m.notes = registry->notes;
  bool fast = !force_reload;
  const auto fields = all_fields(base.strat);
  for (std::size_t j = 0; fast && j < registry->inputs.size(); ++j) {
    fast = find_targets(strat_root, fault_root, *registry, base, fields, j,
                        registry->inputs[j].targets);
  }
  m.base_strat = std::move(base.strat);
  m.base_fault = base.fault;
  m.inputs = registry->inputs;
  check_density_supports(*registry, fault_root, m.base_fault);
  if (fast) {
    m.sampler = analytic::make_field_sampler(m.inputs);
    return m;
  }
  for (auto& in : m.inputs) in.targets.clear();
  m.reloads_each_sample = true;
  if (!force_reload) {
    m.notes.push_back("some model values are derived from uncertain inputs by the loaders (e.g. "
                      "a friction angle or lithology from an uncertain vshale): every sample "
                      "re-reads the input files with the drawn values");
  }
  // Reload path: draw every input in order, then run the loaders with the drawn values.
  m.sampler = [registry, strat_root, fault_root](gsl_rng* rng, analytic::Stratigraphy& strat,
                                                 analytic::Fault& fault) {
    std::vector<double> values(registry->inputs.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = analytic::sample(registry->inputs[i].distribution, rng);
    }
    ProbabilisticReader reader(*registry, false);
    reader.values = &values;
    try {
      Loaded l = load_with(strat_root, fault_root, reader);
      strat = std::move(l.strat);
      fault = l.fault;
    } catch (const InputError& e) {
      throw InputError(std::string("with sampled input values: ") + e.what());
    }
  };
  return m;
}

}  // namespace smear::cli
