// libFuzzer entry for the `smear predict` input loaders (cli/support/model_input.hpp).
// The first byte picks the loader, the rest is the document:
//   0: stratigraphy.json, then predict() with a fixed fault and the JSON writers
//   1: fault.json, then predict() with a fixed stratigraphy and the JSON writers
//   2: calibration file
// InputError is the expected outcome for bad input; anything else (a crash, a sanitizer
// report, another exception escaping) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "smear/analytic/prediction.hpp"
#include "support/json_input.hpp"
#include "support/model_input.hpp"
#include "support/prediction_output.hpp"

using namespace smear;

namespace {

const analytic::Stratigraphy& fixed_stratigraphy() {
  static const analytic::Stratigraphy s = cli::load_stratigraphy(cli::JsonNode::parse(
      R"({"layers":[{"name":"s","thickness_m":20,"lithology":"sand","friction_angle_deg":35,"vshale":0.1},
                    {"name":"c","thickness_m":10,"lithology":"clay","friction_angle_deg":12,"vshale":0.8},
                    {"name":"b","thickness_m":30,"lithology":"sand","friction_angle_deg":35,"vshale":0.15}]})",
      "fixed"));
  return s;
}
const analytic::Fault& fixed_fault() {
  static const analytic::Fault f = cli::load_fault(cli::JsonNode::parse(
      R"({"throw_m":50,"dip_deg":70,"depth_top_m":1200,"max_burial_m":2500,"stations":50})",
      "fixed"));
  return f;
}

void predict_and_write(const analytic::Stratigraphy& s, const analytic::Fault& f) {
  // Bound the work per input (stations × layers) so the fuzzer keeps its pace.
  const double work = static_cast<double>(f.stations) *
                      static_cast<double>(s.footwall.size() + s.hanging_wall.size());
  if (work > 2.0e5) return;
  const auto p = analytic::predict(s, f, {});
  (void)cli::prediction_json_text(p, f);
  (void)cli::stations_csv_text(p);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto root = cli::JsonNode::parse(text, "fuzz.json");
    switch (data[0] % 3) {
      case 0:
        predict_and_write(cli::load_stratigraphy(root), fixed_fault());
        break;
      case 1:
        predict_and_write(fixed_stratigraphy(), cli::load_fault(root));
        break;
      default:
        (void)cli::load_calibration(root, "fuzz.json");
        break;
    }
  } catch (const cli::InputError&) {
    // Bad input, reported properly: fine.
  }
  return 0;
}
