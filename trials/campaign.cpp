#include "trials/campaign.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <set>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "controller/text_file.hpp"
#include "controller/toml_names.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"
#include "sim/trial_parameters.hpp"
#include "storage/text_limits.hpp"
#include "trials/backend.hpp"

namespace graspctl {
namespace {

constexpr std::uint64_t kMaxSeed = (std::uint64_t{1} << 63) - 1;

// splitmix64: a stable mixing function, the same on every platform and library
constexpr std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t hash_text(std::string_view text) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ULL;  // FNV-1a
  for (unsigned char c : text)
    h = (h ^ c) * 0x100000001B3ULL;
  return h;
}

// a number in [0, 1) from a 64-bit value
double unit(std::uint64_t x) noexcept {
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

std::string where(std::string_view source, const toml::source_region& region) {
  return fmt::format("{}:{}:{}", source, std::max<std::uint32_t>(region.begin.line, 1),
                     std::max<std::uint32_t>(region.begin.column, 1));
}

// reads typed fields of one table, naming file:line:column and the field in every error
class Reader {
 public:
  Reader(std::string_view source, const toml::table& table, std::string path)
      : source_(source), table_(table), path_(std::move(path)) {}

  [[noreturn]] void fail_at(const toml::source_region& region, std::string_view key,
                            const std::string& what) const {
    throw ConfigError(fmt::format("campaign {}: {}: {}", where(source_, region), field(key), what));
  }
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    const toml::node* node = table_.get(key);
    fail_at(node != nullptr ? node->source() : table_.source(), key, what);
  }
  std::string field(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }
  bool has(std::string_view key) const { return table_.contains(key); }
  const toml::node* node(std::string_view key) const { return table_.get(key); }

  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& [key, value] : table_) {
      if (std::find(known.begin(), known.end(), key.str()) == known.end()) {
        std::string list;
        for (auto k : known)
          list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
        fail_at(key.source().begin.line > 0 ? key.source() : value.source(), key.str(),
                fmt::format("unknown key (expected one of: {})", list));
      }
    }
  }

  std::string string_or(std::string_view key, std::string fallback) const {
    const toml::node* n = node(key);
    if (n == nullptr) return fallback;
    if (auto v = n->value_exact<std::string>()) return *v;
    fail(key, fmt::format("expected a string, found {}", toml_type_name(*n)));
  }
  //! a free text the database keeps, within its limit
  std::string text_or(std::string_view key, const TextLimit& limit) const {
    std::string text = string_or(key, "");
    const std::string problem = text_problem(limit, text);
    if (!problem.empty()) fail(key, problem);
    return text;
  }
  std::string string(std::string_view key) const {
    if (!has(key)) fail(key, "missing (expected a string)");
    return string_or(key, "");
  }
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = node(key);
    if (n == nullptr) fail(key, fmt::format("missing (expected an integer from {} to {})", lo, hi));
    auto v = n->value_exact<std::int64_t>();
    if (!v) fail(key, fmt::format("expected an integer, found {}", toml_type_name(*n)));
    if (*v < lo || *v > hi)
      fail(key, fmt::format("expected an integer from {} to {}, found {}", lo, hi, *v));
    return *v;
  }
  double number(std::string_view key) const {
    const toml::node* n = node(key);
    if (n == nullptr) fail(key, "missing (expected a number)");
    return number_of(*n, key);
  }
  double number_of(const toml::node& n, std::string_view key) const {
    const TomlNumber v = toml_number(n);
    if (!v.problem.empty()) fail_at(n.source(), key, v.problem);
    return v.value;
  }
  const toml::array& array(std::string_view key) const {
    const toml::node* n = node(key);
    if (n == nullptr) fail(key, "missing (expected an array)");
    if (!n->is_array()) fail(key, fmt::format("expected an array, found {}", toml_type_name(*n)));
    if (n->as_array()->empty()) fail(key, "the array is empty (expected at least one entry)");
    return *n->as_array();
  }
  Reader sub(std::string_view key) const {
    const toml::node* n = node(key);
    if (n == nullptr || !n->is_table())
      fail(key, fmt::format("expected a table, found {}", n ? toml_type_name(*n) : "nothing"));
    return Reader(source_, *n->as_table(), field(key));
  }
  const toml::table& raw() const { return table_; }
  std::string_view source() const { return source_; }

 private:
  std::string_view source_;
  const toml::table& table_;
  std::string path_;
};

std::vector<std::string> read_strings(const Reader& r, std::string_view key) {
  std::vector<std::string> out;
  for (const toml::node& n : r.array(key)) {
    auto v = n.value_exact<std::string>();
    if (!v)
      r.fail_at(n.source(), key, fmt::format("expected strings, found {}", toml_type_name(n)));
    out.push_back(*v);
  }
  return out;
}

std::vector<std::pair<int, toml::source_region>> read_forms(const Reader& r) {
  std::vector<std::pair<int, toml::source_region>> out;
  for (const toml::node& n : r.array("forms")) {
    auto v = n.value_exact<std::int64_t>();
    if (!v || (*v != 2 && *v != 3 && *v != 5))
      r.fail_at(n.source(), "forms", "expected finger forms 2, 3 or 5");
    out.emplace_back(static_cast<int>(*v), n.source());
  }
  return out;
}

std::vector<Approach> read_approaches(const Reader& r) {
  std::vector<Approach> out;
  for (const toml::node& n : r.array("approaches")) {
    auto v = n.value_exact<std::string>();
    auto a = v ? parse_approach(*v) : std::nullopt;
    if (!a) r.fail_at(n.source(), "approaches", "expected \"top\" or \"side\"");
    out.push_back(*a);
  }
  return out;
}

void add_grasps(const Reader& r, std::vector<CampaignGrasp>& out) {
  if (r.has("object") && r.has("objects"))
    r.fail("objects", "give either object = \"ID\" or objects = [...], not both");
  const auto objects_node = r.node("objects");
  std::vector<std::string> objects =
      objects_node ? read_strings(r, "objects") : std::vector<std::string>{r.string("object")};
  const auto forms = read_forms(r);
  const auto approaches = read_approaches(r);
  static const std::regex kId("[a-z0-9_]+");
  const ObjectCatalogue& catalogue = ObjectCatalogue::default_catalogue();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string& object = objects[i];
    // where this object is named: its element of objects = [...], or object = "..."
    const auto fail_here = [&](const std::string& what) {
      if (objects_node != nullptr) r.fail_at(r.array("objects")[i].source(), "objects", what);
      r.fail("object", what);
    };
    if (!std::regex_match(object, kId))
      fail_here(fmt::format("'{}' is not an object id (lowercase letters, digits, _)", object));
    if (!catalogue.contains(object)) {
      std::string ids;
      for (const auto& o : catalogue.objects())
        ids += (ids.empty() ? "" : ", ") + o.id;
      fail_here(fmt::format("no object called '{}' in the catalogue (objects: {})", object, ids));
    }
    for (const auto& [form, region] : forms)
      for (Approach a : approaches) {
        CampaignGrasp g{object, form, a};
        for (const CampaignGrasp& other : out)
          if (other.object == g.object && other.form == g.form && other.approach == g.approach)
            r.fail_at(region, "forms",
                      fmt::format("{} with {} fingers from the {} is listed twice", object, form,
                                  to_string(a)));
        out.push_back(g);
      }
  }
}

// how far off its expected place an object may stand for the shipped hand, along each axis [mm]
double reach_mm() {
  return max_offset(default_hand_model()) * 1e3;
}

std::pair<double, double> read_range(const Reader& r, std::string_view key) {
  const toml::array& a = r.array(key);
  if (a.size() != 2) r.fail(key, "expected [min, max] in mm");
  const double lo = r.number_of(a[0], key);
  const double hi = r.number_of(a[1], key);
  if (lo > hi) r.fail(key, fmt::format("the grid is empty: min {} is above max {}", lo, hi));
  if (std::abs(lo) > kMaxOffsetMm || std::abs(hi) > kMaxOffsetMm)
    r.fail(key,
           fmt::format("expected offsets within +-{} mm, found [{}, {}]", kMaxOffsetMm, lo, hi));
  const double reach = reach_mm();
  if (std::max(std::abs(lo), std::abs(hi)) > reach + 1e-9)
    r.fail(key, fmt::format("offsets up to {:g} mm are beyond the hand's reach (at most {:.0f} mm "
                            "along each axis)",
                            std::max(std::abs(lo), std::abs(hi)), reach));
  return {lo, hi};
}

// one entry of the [sweep] table: a parameter's name, its list of values and where its key is
struct SweepEntry {
  std::string name;
  const toml::node* values = nullptr;
  toml::source_region region;
};

// the entries of [sweep], flattened: a dotted key (controller.closing_speed = [...]) is a nested
// table to TOML, a quoted one ("controller.closing_speed" = [...]) one key with dots in it; both
// name the same parameter. An empty nested table is an entry (and refused as not a list).
void sweep_entries(const toml::table& table, const std::string& prefix,
                   std::vector<SweepEntry>& out) {
  for (const auto& [key, value] : table) {
    const std::string name =
        prefix.empty() ? std::string(key.str()) : fmt::format("{}.{}", prefix, key.str());
    if (value.is_table() && !value.as_table()->empty()) {
      sweep_entries(*value.as_table(), name, out);
      continue;
    }
    out.push_back({name, &value, key.source().begin.line > 0 ? key.source() : value.source()});
  }
}

// a ConfigError of the parameter registry, placed at a node of the file
[[noreturn]] void fail_parameter(std::string_view source, const toml::source_region& region,
                                 std::string_view table, const ConfigError& e) {
  throw ConfigError(fmt::format("campaign {}: {}: {}", where(source, region), table, e.what()));
}

// a * b, or SIZE_MAX when it does not fit
std::size_t times(std::size_t a, std::size_t b) noexcept {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a)
    return std::numeric_limits<std::size_t>::max();
  return a * b;
}

std::string read_text(const std::filesystem::path& path) {
  TextFile file = read_text_file(path);
  if (!file.error.empty())
    throw ConfigError(fmt::format("campaign {}: {}", path.string(), file.error));
  return std::move(file.text);
}

// name, label, description, operator, backend, seed and repetitions
void read_identity(const Reader& r, Campaign& c) {
  c.name = r.string("name");
  static const std::regex kName("[A-Za-z0-9][A-Za-z0-9_.-]{0,63}");
  if (!std::regex_match(c.name, kName))
    r.fail("name", fmt::format("'{}' is not a campaign name (1 to 64 letters, digits, '_', '.', "
                               "'-', starting with a letter or digit)",
                               c.name));
  c.label = r.text_or("label", kLabelLimit);
  c.description = r.text_or("description", kDescriptionLimit);
  c.operator_name = r.text_or("operator", kOperatorLimit);
  c.backend = r.string_or("backend", "sim");
  static const std::regex kBackend("sim|emulator|can:[A-Za-z0-9_.-]{1,15}");
  if (!std::regex_match(c.backend, kBackend))
    r.fail("backend",
           fmt::format("expected \"sim\", \"emulator\" or \"can:IFACE\" (a CAN interface "
                       "name), found \"{}\"",
                       c.backend));
  if (r.has("seed")) c.seed = static_cast<std::uint64_t>(r.integer("seed", 0, INT64_MAX));
  if (r.has("repetitions")) c.repetitions = static_cast<int>(r.integer("repetitions", 1, 1000));
}

void read_strategies(const Reader& r, Campaign& c) {
  if (!r.has("strategies")) return;
  c.strategies.clear();
  for (const toml::node& n : r.array("strategies")) {
    auto v = n.value_exact<std::string>();
    auto s = v ? parse_strategy(*v) : std::nullopt;
    if (!s) r.fail_at(n.source(), "strategies", "expected \"adaptive\" or \"non_adaptive\"");
    if (std::find(c.strategies.begin(), c.strategies.end(), *s) != c.strategies.end())
      r.fail_at(n.source(), "strategies", fmt::format("\"{}\" is listed twice", *v));
    c.strategies.push_back(*s);
  }
  std::sort(c.strategies.begin(), c.strategies.end());
}

// the engine name at node n, checked: known and in this build
Engine engine_at(const Reader& r, const toml::node& n, std::string_view key) {
  const auto v = n.value_exact<std::string>();
  const auto e = v ? parse_engine(*v) : std::nullopt;
  if (!e) r.fail_at(n.source(), key, "expected \"ode\" or \"mujoco\"");
  try {
    sim::require_engine(*e);
  } catch (const ConfigError& err) {
    r.fail_at(n.source(), key, err.what());
  }
  return *e;
}

// engine = "NAME" or engines = ["ode", "mujoco"]: the simulation's physics engines, each trial
// run on every one of them (docs/simulation.md); ODE when neither is given
void read_engines(const Reader& r, Campaign& c) {
  if (r.has("engine") && r.has("engines"))
    r.fail("engines", "give either engine or engines, not both");
  const char* key = r.has("engine") ? "engine" : "engines";
  if (!r.has(key)) return;
  if (is_real_hand(c.backend))
    r.fail(key, fmt::format("backend '{}' is a hand: the physics engine is the simulation's",
                            c.backend));
  c.engines.clear();
  if (r.has("engine")) {
    c.engines.push_back(engine_at(r, *r.node("engine"), "engine"));
    return;
  }
  for (const toml::node& n : r.array("engines")) {
    const Engine e = engine_at(r, n, "engines");
    if (std::find(c.engines.begin(), c.engines.end(), e) != c.engines.end())
      r.fail_at(n.source(), "engines", fmt::format("\"{}\" is listed twice", to_string(e)));
    c.engines.push_back(e);
  }
  std::sort(c.engines.begin(), c.engines.end());
}

// grasps: either the cross product of objects, forms and approaches, or [[grasps]] tables
void read_grasp_list(const Reader& r, std::string_view source, Campaign& c) {
  const bool flat = r.has("objects") || r.has("forms") || r.has("approaches");
  if (flat && r.has("grasps"))
    r.fail("grasps", "give either objects/forms/approaches or [[grasps]] tables, not both");
  if (flat) {
    add_grasps(r, c.grasps);
    return;
  }
  const toml::node* g = r.node("grasps");
  if (g == nullptr)
    r.fail("grasps", "missing (expected objects, forms and approaches, or [[grasps]] tables)");
  if (!g->is_array_of_tables() || g->as_array()->empty())
    r.fail("grasps", "expected [[grasps]] tables with object, forms and approaches");
  std::size_t i = 0;
  for (const toml::node& n : *g->as_array()) {
    Reader gr(source, *n.as_table(), fmt::format("grasps[{}]", i++));
    gr.only({"object", "objects", "forms", "approaches"});
    add_grasps(gr, c.grasps);
  }
}

GridPlacement read_grid(const Reader& gr) {
  gr.only({"x_mm", "y_mm", "step_mm"});
  GridPlacement p;
  std::tie(p.x_min_mm, p.x_max_mm) = read_range(gr, "x_mm");
  std::tie(p.y_min_mm, p.y_max_mm) = read_range(gr, "y_mm");
  p.step_mm = gr.number("step_mm");
  if (p.step_mm < 0.1 || p.step_mm > 2 * kMaxOffsetMm)
    gr.fail("step_mm", fmt::format("expected a step from 0.1 to {} mm, found {}", 2 * kMaxOffsetMm,
                                   p.step_mm));
  return p;
}

RandomPlacement read_random(const Reader& rr) {
  rr.only({"count", "radius_mm", "across_mm"});
  RandomPlacement p;
  p.count = static_cast<int>(rr.integer("count", 1, 100000));
  p.radius_mm = rr.number("radius_mm");
  if (rr.has("across_mm")) {
    p.across_mm = rr.number("across_mm");
    if (p.across_mm <= 0.0 || p.across_mm > reach_mm() + 1e-9)
      rr.fail("across_mm",
              fmt::format("expected a semi-axis above 0 and at most the hand's reach of {:.0f} mm, "
                          "found {}",
                          reach_mm(), p.across_mm));
  }
  if (p.radius_mm <= 0.0 || p.radius_mm > kMaxOffsetMm)
    rr.fail("radius_mm", fmt::format("expected a radius above 0 and at most {} mm, found {}",
                                     kMaxOffsetMm, p.radius_mm));
  if (p.radius_mm > reach_mm() + 1e-9)
    rr.fail("radius_mm",
            fmt::format("placements up to {:g} mm off are beyond the hand's reach (at most "
                        "{:.0f} mm along each axis)",
                        p.radius_mm, reach_mm()));
  return p;
}

// placement: a grid of offsets or random placements, exactly one
void read_placement(const Reader& r, Campaign& c) {
  if (r.has("grid") == r.has("random"))
    r.fail(r.has("grid") ? "random" : "grid",
           "give exactly one of [grid] (x_mm, y_mm, step_mm) and [random] (count, radius_mm)");
  if (r.has("grid"))
    c.placement = read_grid(r.sub("grid"));
  else
    c.placement = read_random(r.sub("random"));
}

void read_controller(const Reader& r, std::string_view source, Campaign& c) {
  if (!r.has("controller")) return;
  Reader cr = r.sub("controller");
  for (const auto& [key, value] : cr.raw()) {
    static const std::regex kParam("[a-z][a-z0-9_]*");
    // a dotted key (controller.closing_speed = 1) is a table to TOML; a quoted one holds dots
    if (value.is_table() || std::string_view(key.str()).find('.') != std::string_view::npos)
      cr.fail_at(key.source(), key.str(),
                 "[controller] takes a controller parameter by its bare name (closing_speed = "
                 "0.02, not controller.closing_speed); physics, trial and object parameters are "
                 "swept in [sweep] (physics.step = [0.0005]), not set here");
    if (!std::regex_match(std::string(key.str()), kParam))
      cr.fail(key.str(), "expected a controller parameter name");
    const double v = cr.number_of(value, key.str());
    try {
      check_trial_parameter(key.str(), v);
    } catch (const ConfigError& e) {
      fail_parameter(source, value.source(), "controller", e);
    }
    c.controller.emplace_back(std::string(key.str()), v);
  }
  std::sort(c.controller.begin(), c.controller.end());
}

// [disturbance]: the test after the hold (docs/quality.md), a simulated campaign's only; each
// value is checked where it stands, so that an error names its line
void read_disturbance(const Reader& r, Campaign& c) {
  if (!r.has("disturbance")) return;
  Reader dr = r.sub("disturbance");
  if (is_real_hand(c.backend))
    r.fail("disturbance",
           fmt::format("backend '{}' is a hand: the disturbance test is the simulation's (it "
                       "pushes the simulated object); on a hand the operator judges a manual bump "
                       "or pull in the verdict form",
                       c.backend));
  dr.only({"kind", "magnitude", "duration_s", "move_threshold_mm", "recover_time_s"});
  const std::string kind = dr.string("kind");
  const auto parsed = parse_disturbance_kind(kind);
  if (!parsed || *parsed == DisturbanceKind::kNone)
    dr.fail("kind", fmt::format("expected \"pull6\" or \"bump\", found \"{}\"", kind));
  DisturbanceParams d;
  d.kind = *parsed;
  const auto take = [&](std::string_view key, double scale, double& field) {
    if (!dr.has(key)) return;
    field = dr.number(key) * scale;
    try {
      d.validate();
    } catch (const ConfigError& e) {
      dr.fail(key, e.what());
    }
  };
  take("magnitude", 1.0, d.magnitude);
  take("duration_s", 1.0, d.duration);
  take("move_threshold_mm", 1e-3, d.move_threshold);
  take("recover_time_s", 1.0, d.recover_time);
  c.disturbance = d;
}

// why a [sweep] name without a group is refused, with what the user most likely meant
std::string unqualified_sweep_name(const std::string& name) {
  if (name.empty())
    return "an empty parameter name: a swept parameter is named with its group, for example "
           "controller.closing_speed = [0.01, 0.02] (graspctl parameters lists them)";
  for (const char* group : {"controller", "physics", "trial", "object"})
    if (name == group)
      return fmt::format(
          "parameter '{}': that is a group; name one of its parameters, for example {}.NAME = "
          "[...] (graspctl parameters lists them)",
          name, name);
  for (const TrialParameter& p : trial_parameters())
    if (p.name.ends_with("." + name))
      return fmt::format(
          "parameter '{}': a swept parameter is named with its group: {} (graspctl parameters "
          "lists them)",
          name, p.name);
  return fmt::format(
      "parameter '{}': unknown; a swept parameter is named with its group, as GROUP.NAME "
      "(controller, physics, trial or object; graspctl parameters lists them)",
      name);
}

// the parameter a [sweep] entry names, refused when it cannot be swept in this campaign
const TrialParameter& swept_parameter(const Reader& r, const Reader& sr, std::string_view source,
                                      const SweepEntry& e, const Campaign& c) {
  const TrialParameter* p = nullptr;
  try {
    if (e.name.find('.') == std::string::npos) throw ConfigError(unqualified_sweep_name(e.name));
    p = &require_trial_parameter(e.name);
  } catch (const ConfigError& error) {
    fail_parameter(source, e.region, "sweep", error);
  }
  if (is_real_hand(c.backend) && !p->on_hand())
    sr.fail_at(e.region, e.name,
               fmt::format("backend '{}' is a hand, which honours controller parameters only "
                           "(the world, the trial's script and the object are the real "
                           "ones); sweep controller.NAME, or run the campaign on backend "
                           "\"sim\"",
                           c.backend));
  if (p->group == ParameterGroup::kController) {
    const auto set = std::find_if(c.controller.begin(), c.controller.end(),
                                  [&](const auto& kv) { return kv.first == p->controller_name; });
    if (set != c.controller.end()) {
      const toml::node* fixed = r.sub("controller").node(p->controller_name);
      sr.fail_at(e.region, e.name,
                 fmt::format("also set in [controller] (line {}): give a parameter either a "
                             "value there or values to sweep here",
                             fixed != nullptr ? fixed->source().begin.line : 0));
    }
  }
  for (const auto& [other, values] : c.sweep)
    if (other == p->name) sr.fail_at(e.region, e.name, "listed twice");
  return *p;
}

// the values of one [sweep] entry, each checked against the parameter's range
std::vector<double> swept_values(const Reader& sr, std::string_view source, const SweepEntry& e,
                                 const TrialParameter& p) {
  if (!e.values->is_array())
    sr.fail_at(e.values->source(), e.name,
               fmt::format("expected a list of numbers, for example [{}], found {}",
                           p.default_value ? fmt::format("{}", *p.default_value) : "0.5",
                           toml_type_name(*e.values)));
  const toml::array& list = *e.values->as_array();
  if (list.empty())
    sr.fail_at(e.values->source(), e.name, "the list is empty (expected at least one value)");
  std::vector<double> values;
  for (const toml::node& n : list) {
    const double v = sr.number_of(n, e.name);
    try {
      check_trial_parameter(p.name, v);
    } catch (const ConfigError& error) {
      fail_parameter(source, n.source(), "sweep", error);
    }
    if (std::find(values.begin(), values.end(), v) != values.end())
      sr.fail_at(n.source(), e.name, fmt::format("the value {} is listed twice", v));
    values.push_back(v);
  }
  return values;
}

// [sweep]: parameters by qualified name, each with a list of values
void read_sweep(const Reader& r, std::string_view source, Campaign& c) {
  if (!r.has("sweep")) return;
  const toml::node* node = r.node("sweep");
  if (!node->is_table())
    r.fail("sweep", fmt::format("expected a table of parameter names, each with a list of "
                                "values, found {}",
                                toml_type_name(*node)));
  Reader sr(source, *node->as_table(), "sweep");
  std::vector<SweepEntry> entries;
  sweep_entries(*node->as_table(), "", entries);
  // in the file's order (TOML tables iterate by key), so that of two entries of one name the
  // later one is the one refused
  std::stable_sort(entries.begin(), entries.end(), [](const SweepEntry& a, const SweepEntry& b) {
    return std::make_pair(a.region.begin.line, a.region.begin.column) <
           std::make_pair(b.region.begin.line, b.region.begin.column);
  });
  for (const SweepEntry& e : entries) {
    const TrialParameter& p = swept_parameter(r, sr, source, e, c);
    c.sweep.emplace_back(p.name, swept_values(sr, source, e, p));
  }
  std::sort(c.sweep.begin(), c.sweep.end());
}

// "physics.step = 0.0004, controller.closing_speed = 0.02"
std::string setting_text(const ParameterValues& values) {
  std::string out;
  for (const auto& [name, value] : values)
    out += fmt::format("{}{} = {:g}", out.empty() ? "" : ", ", name, value);
  return out;
}

// a setting of [controller]'s values alone that cannot run: refused at the entry the error names
[[noreturn]] void fail_at_controller(const Reader& r, const ConfigError& e) {
  const std::string_view what = e.what();
  if (!r.has("controller")) r.fail("controller", e.what());
  Reader cr = r.sub("controller");
  for (const auto& [key, value] : cr.raw())
    if (what.find(key.str()) != std::string_view::npos)
      cr.fail_at(value.source(), key.str(), e.what());
  r.fail("controller", e.what());
}

// every combination of the swept values of the controller and the physics, with [controller]'s,
// is one setting a simulated trial can run (the values together: the controller's checks, a
// control cycle of a whole number of physics steps); a combination that is not is refused at the
// line of its value of the last such entry in the file, before anything is stored. The script's
// and the object's parameters act alone: their ranges were checked where they stand.
void check_settings(const Reader& r, std::string_view source, const Campaign& c) {
  if (c.backend != "sim") return;
  std::vector<SweepEntry> entries;
  if (r.has("sweep")) sweep_entries(*r.node("sweep")->as_table(), "", entries);
  std::vector<std::pair<const SweepEntry*, const std::vector<double>*>> joint;
  for (const SweepEntry& e : entries) {
    const TrialParameter& p = require_trial_parameter(e.name);
    if (p.group != ParameterGroup::kController && p.group != ParameterGroup::kPhysics) continue;
    for (const auto& [name, values] : c.sweep)
      if (name == p.name) joint.emplace_back(&e, &values);
  }
  ParameterValues setting(c.controller.begin(), c.controller.end());
  const std::size_t fixed = setting.size();
  for (const auto& [entry, values] : joint)
    setting.emplace_back(require_trial_parameter(entry->name).name, 0.0);
  std::vector<std::size_t> at(joint.size(), 0);
  for (;;) {
    for (std::size_t k = 0; k < joint.size(); ++k)
      setting[fixed + k].second = (*joint[k].second)[at[k]];
    try {
      check_simulated_setting(setting);
    } catch (const ConfigError& e) {
      if (joint.empty()) fail_at_controller(r, e);
      const SweepEntry& last = *joint.back().first;
      fail_parameter(
          source, (*last.values->as_array())[at.back()].source(), "sweep",
          ConfigError(fmt::format(
              "the setting {} cannot run: {}",
              setting_text({setting.begin() + static_cast<std::ptrdiff_t>(fixed), setting.end()}),
              e.what())));
    }
    std::size_t k = 0;
    while (k < at.size() && ++at[k] == joint[k].second->size())
      at[k++] = 0;
    if (k == at.size()) return;
  }
}

// the offsets of one grasp: the grid's cells or the random placements
std::size_t placement_count(const Campaign& c) {
  if (const auto* g = std::get_if<GridPlacement>(&c.placement))
    return GridPlacement::axis(g->x_min_mm, g->x_max_mm, g->step_mm).size() *
           GridPlacement::axis(g->y_min_mm, g->y_max_mm, g->step_mm).size();
  return static_cast<std::size_t>(std::get<RandomPlacement>(c.placement).count);
}

void check_size(const Reader& r, const Campaign& c) {
  const std::size_t n = c.trial_count();
  if (n == 0) r.fail("grid", "the plan has no trials");
  if (n <= kMaxTrials) return;
  const std::string count = n == std::numeric_limits<std::size_t>::max()
                                ? "more trials than can be counted"
                                : fmt::format("{} trials", n);
  // named at its largest factor: the placements, the swept combinations or the repetitions
  const std::size_t placements = placement_count(c);
  const std::size_t combinations = c.sweep_combinations_count();
  const auto reps = static_cast<std::size_t>(c.repetitions);
  std::string key = r.has("grid") ? "grid" : "random";
  if (combinations > placements && combinations >= reps) key = "sweep";
  if (reps > placements && reps > combinations) key = "repetitions";
  r.fail(key, fmt::format("the plan has {}{}, more than the {} a campaign may have", count,
                          c.sweep.empty() ? ""
                                          : fmt::format(" ({} combinations of swept values)",
                                                        c.sweep_combinations_count()),
                          kMaxTrials));
}

}  // namespace

std::vector<double> GridPlacement::axis(double min_mm, double max_mm, double step_mm) {
  std::vector<double> out;
  const auto n = static_cast<long>(std::floor((max_mm - min_mm) / step_mm + 1e-9));
  for (long i = 0; i <= n; ++i) {
    // round to a micrometre so that 0.1-mm steps give clean values
    out.push_back(std::round((min_mm + static_cast<double>(i) * step_mm) * 1e3) / 1e3);
  }
  return out;
}

Campaign Campaign::from_toml(std::string_view text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("campaign {}: {}", where(source, e.source()), e.description()));
  }
  Reader r(source, root, "");
  r.only({"name", "label", "description", "operator", "backend", "engine", "engines", "seed",
          "repetitions", "strategies", "objects", "forms", "approaches", "grasps", "grid", "random",
          "controller", "sweep", "disturbance"});
  Campaign c;
  read_identity(r, c);
  read_strategies(r, c);
  read_engines(r, c);
  read_grasp_list(r, source, c);
  read_placement(r, c);
  read_controller(r, source, c);
  read_sweep(r, source, c);
  read_disturbance(r, c);
  check_size(r, c);
  check_settings(r, source, c);
  return c;
}

Campaign Campaign::from_file(const std::filesystem::path& path) {
  return from_toml(read_text(path), path.string());
}

std::vector<std::string> Campaign::preset_names() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(data_dir() / "presets", ec))
    if (e.path().extension() == ".toml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

Campaign Campaign::preset(std::string_view name) {
  const auto names = preset_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names)
      list += (list.empty() ? "" : ", ") + n;
    throw ConfigError(fmt::format("no preset called '{}' (presets: {})", name,
                                  list.empty() ? "none found" : list));
  }
  return from_file(data_dir() / "presets" / (std::string(name) + ".toml"));
}

std::string Campaign::plan_json() const {
  nlohmann::json j;
  j["format"] = 1;
  j["name"] = name;
  j["label"] = label;
  j["description"] = description;
  j["operator"] = operator_name;
  j["backend"] = backend;
  j["seed"] = seed;
  j["repetitions"] = repetitions;
  for (Strategy s : strategies)
    j["strategies"].push_back(to_string(s));
  // only when not ODE alone, so that the plans written before there was a choice read as they did
  if (engines != std::vector<Engine>{Engine::kOde})
    for (Engine e : engines)
      j["engines"].push_back(to_string(e));
  for (const CampaignGrasp& g : grasps)
    j["grasps"].push_back(
        {{"object", g.object}, {"form", g.form}, {"approach", to_string(g.approach)}});
  if (const auto* g = std::get_if<GridPlacement>(&placement)) {
    j["grid"] = {{"x_mm", {g->x_min_mm, g->x_max_mm}},
                 {"y_mm", {g->y_min_mm, g->y_max_mm}},
                 {"step_mm", g->step_mm}};
  } else {
    const auto& p = std::get<RandomPlacement>(placement);
    j["random"] = {{"count", p.count}, {"radius_mm", p.radius_mm}};
    // only for an ellipse, so that the plans of disks read as they always did
    if (p.across_mm > 0.0) j["random"]["across_mm"] = p.across_mm;
  }
  j["controller"] = nlohmann::json::object();
  for (const auto& [k, v] : controller)
    j["controller"][k] = v;
  // only when there is one, so that the plans of campaigns without a sweep read as they always
  // did (a stored plan that changed its text would need a new revision)
  for (const auto& [k, values] : sweep)
    j["sweep"][k] = values;
  // the same: only when the campaign asks for the test
  if (disturbance.kind != DisturbanceKind::kNone)
    j["disturbance"] = {{"kind", to_string(disturbance.kind)},
                        {"magnitude", disturbance.magnitude},
                        {"duration_s", disturbance.duration},
                        {"move_threshold_mm", disturbance.move_threshold * 1e3},
                        {"recover_time_s", disturbance.recover_time}};
  return j.dump();
}

CampaignInfo Campaign::info(int revision) const {
  CampaignInfo i;
  i.name = name;
  i.revision = revision;
  i.label = label;
  i.description = description;
  i.operator_name = operator_name;
  i.backend = backend;
  i.placement = is_grid() ? "grid" : "random";
  if (const auto* g = std::get_if<GridPlacement>(&placement)) i.grid_step_mm = g->step_mm;
  i.plan = plan_json();
  return i;
}

std::size_t Campaign::trial_count() const {
  const std::size_t cells = placement_count(*this);
  std::size_t n = times(grasps.size(), static_cast<std::size_t>(repetitions));
  n = times(n, cells);
  n = times(n, strategies.size());
  n = times(n, engines.size());
  return times(n, sweep_combinations_count());
}

std::size_t Campaign::sweep_combinations_count() const {
  std::size_t n = 1;
  for (const auto& swept : sweep)
    n = times(n, swept.second.size());
  return n;
}

std::vector<std::vector<std::pair<std::string, double>>> Campaign::sweep_combinations() const {
  // an odometer over the lists, the last name's digit turning fastest
  std::vector<std::vector<std::pair<std::string, double>>> out;
  std::vector<std::size_t> digit(sweep.size(), 0);
  for (;;) {
    std::vector<std::pair<std::string, double>> combination;
    combination.reserve(sweep.size());
    for (std::size_t k = 0; k < sweep.size(); ++k)
      combination.emplace_back(sweep[k].first, sweep[k].second[digit[k]]);
    out.push_back(std::move(combination));
    std::size_t k = sweep.size();
    while (k > 0 && ++digit[k - 1] == sweep[k - 1].second.size())
      digit[--k] = 0;
    if (k == 0) return out;
  }
}

std::uint64_t trial_seed(std::uint64_t base, const CampaignGrasp& grasp, std::int64_t cell,
                         int repetition) noexcept {
  std::uint64_t h = mix(base);
  h = mix(h ^ hash_text(grasp.object));
  h = mix(h ^ static_cast<std::uint64_t>(grasp.form));
  h = mix(h ^ static_cast<std::uint64_t>(grasp.approach));
  h = mix(h ^ static_cast<std::uint64_t>(cell));
  h = mix(h ^ static_cast<std::uint64_t>(repetition));
  return h & kMaxSeed;
}

std::vector<PlannedTrial> Campaign::expand() const {
  std::vector<PlannedTrial> out;
  out.reserve(trial_count());
  const auto combinations = sweep_combinations();
  int position = 0;
  for (const CampaignGrasp& g : grasps) {
    // the offsets of this grasp: the grid's cells, or this grasp's random placements
    std::vector<std::pair<double, double>> offsets;
    if (const auto* grid = std::get_if<GridPlacement>(&placement)) {
      for (double y : GridPlacement::axis(grid->y_min_mm, grid->y_max_mm, grid->step_mm))
        for (double x : GridPlacement::axis(grid->x_min_mm, grid->x_max_mm, grid->step_mm))
          offsets.emplace_back(x, y);
    } else {
      const auto& p = std::get<RandomPlacement>(placement);
      for (int i = 0; i < p.count; ++i) {
        // uniform in the disk (or the ellipse, scaled across): r = sqrt(u), theta = 2 pi v;
        // rounded to 0.01 mm
        const std::uint64_t h = trial_seed(seed ^ 0x5EEDULL, g, i, -1);
        const double r = std::sqrt(unit(mix(h)));
        const double theta = 2.0 * std::numbers::pi * unit(mix(h + 1));
        const double across = p.across_mm > 0.0 ? p.across_mm : p.radius_mm;
        offsets.emplace_back(std::round(p.radius_mm * r * std::cos(theta) * 100.0) / 100.0,
                             std::round(across * r * std::sin(theta) * 100.0) / 100.0);
      }
    }
    for (const auto& combination : combinations) {
      const std::string params = encode_params(combination);
      for (int rep = 0; rep < repetitions; ++rep)
        for (std::size_t cell = 0; cell < offsets.size(); ++cell)
          for (Engine e : engines)
            for (Strategy s : strategies) {
              PlannedTrial t;
              t.position = position++;
              // a hand's trial has no engine; the emulator's hand is simulated on ODE
              t.engine = backend.starts_with("can:") ? "" : to_string(e);
              t.object = g.object;
              t.form = g.form;
              t.approach = to_string(g.approach);
              t.strategy = to_string(s);
              t.offset_x_mm = offsets[cell].first;
              t.offset_y_mm = offsets[cell].second;
              t.repetition = rep;
              // not of the swept values: every value meets the same conditions
              t.seed = static_cast<std::int64_t>(
                  trial_seed(seed, g, static_cast<std::int64_t>(cell), rep));
              t.params = params;
              out.push_back(std::move(t));
            }
    }
  }
  return out;
}

}  // namespace graspctl
