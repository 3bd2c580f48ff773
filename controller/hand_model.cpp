#include "controller/hand_model.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include "controller/errors.hpp"
#include "controller/text_file.hpp"
#include "controller/toml_names.hpp"

namespace graspctl {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::array<const char*, kDofPerFinger> kJointNames = {"abduction", "base_flexion",
                                                                "medial_flexion"};
constexpr std::array<const char*, kLinksPerFinger> kLinkNames = {"proximal", "medial", "distal"};

// reads typed fields out of one TOML table and names the file, line and field in every error
class Reader {
 public:
  Reader(std::string_view source, const toml::table& table, std::string path)
      : source_(source), table_(table), path_(std::move(path)) {}

  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    const toml::node* node = table_.get(key);
    const auto& region = node != nullptr ? node->source() : table_.source();
    throw ModelError(
        fmt::format("hand model {}:{}: {}: {}", source_, region.begin.line, field(key), what));
  }
  std::string field(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }
  bool has(std::string_view key) const { return table_.contains(key); }

  // every key must be one of known: a typo is an error, not a silently ignored field
  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& [key, node] : table_) {
      if (std::find(known.begin(), known.end(), key.str()) == known.end()) {
        std::string list;
        for (auto k : known)
          list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
        throw ModelError(fmt::format("hand model {}:{}: {}: unknown field (expected one of: {})",
                                     source_, node.source().begin.line, field(key.str()), list));
      }
    }
  }

  double number(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing (expected a number)");
    const TomlNumber v = toml_number(*node);
    if (!v.problem.empty()) fail(key, v.problem);
    return v.value;
  }
  double number_or(std::string_view key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }
  std::string string(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing (expected a string)");
    if (auto v = node->value<std::string>()) return *v;
    fail(key, fmt::format("expected a string, found {}", toml_type_name(*node)));
  }
  bool boolean_or(std::string_view key, bool fallback) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return fallback;
    if (auto v = node->value<bool>()) return *v;
    fail(key, fmt::format("expected true or false, found {}", toml_type_name(*node)));
  }
  Eigen::Vector3d vector3(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing (expected an array of 3 numbers)");
    const toml::array* arr = node->as_array();
    if (arr == nullptr || arr->size() != 3) fail(key, "expected an array of 3 numbers");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      const TomlNumber v = toml_number((*arr)[static_cast<std::size_t>(i)]);
      if (!v.problem.empty()) fail(key, fmt::format("element {}: {}", i, v.problem));
      out[i] = v.value;
    }
    return out;
  }
  const toml::table* table(std::string_view key, bool required) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) {
      if (required) fail(key, "missing (expected a table)");
      return nullptr;
    }
    if (!node->is_table())
      fail(key, fmt::format("expected a table, found {}", toml_type_name(*node)));
    return node->as_table();
  }
  Reader sub(std::string_view key, bool required = true) const {
    const toml::table* t = table(key, required);
    static const toml::table kEmpty;
    return Reader(source_, t != nullptr ? *t : kEmpty, field(key));
  }
  const toml::table& raw() const { return table_; }
  std::string_view source() const { return source_; }

  // a number that must be positive (or non-negative)
  double positive(std::string_view key, bool allow_zero = false) const {
    double v = number(key);
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
      fail(key, fmt::format("expected a {} number, found {}",
                            allow_zero ? "non-negative" : "positive", v));
    return v;
  }

 private:
  std::string_view source_;
  const toml::table& table_;
  std::string path_;
};

JointLimits read_joint(const Reader& r, const JointLimits* base) {
  r.only({"lower_deg", "upper_deg", "max_torque", "max_velocity_deg", "armature", "damping"});
  JointLimits j = base != nullptr ? *base : JointLimits{};
  auto get = [&](std::string_view key, double current, double scale) {
    if (r.has(key)) return r.number(key) * scale;
    if (base == nullptr) r.fail(key, "missing (expected a number)");
    return current;
  };
  j.lower = get("lower_deg", j.lower, kDeg);
  j.upper = get("upper_deg", j.upper, kDeg);
  j.max_torque = get("max_torque", j.max_torque, 1.0);
  j.max_velocity = get("max_velocity_deg", j.max_velocity, kDeg);
  j.armature = get("armature", j.armature, 1.0);
  j.damping = get("damping", j.damping, 1.0);
  return j;
}

LinkModel read_link(const Reader& r, const LinkModel* base) {
  r.only({"length", "radius", "mass", "com", "inertia"});
  LinkModel l = base != nullptr ? *base : LinkModel{};
  auto get = [&](std::string_view key, double current) {
    if (r.has(key)) return r.number(key);
    if (base == nullptr) r.fail(key, "missing (expected a number)");
    return current;
  };
  l.length = r.has("length") ? r.positive("length") : get("length", l.length);
  l.radius = r.has("radius") ? r.positive("radius") : get("radius", l.radius);
  l.mass = r.has("mass") ? r.positive("mass") : get("mass", l.mass);
  l.com = get("com", l.com);
  if (r.has("inertia")) {
    l.inertia = r.vector3("inertia");
  } else if (base == nullptr) {
    r.fail("inertia", "missing (expected [ixx, iyy, izz] in kg m^2)");
  }
  return l;
}

// a finger's joints, links and skin: from the defaults table, overridden per finger
void read_finger_body(const Reader& r, FingerModel& f, bool is_default) {
  if (auto joints = r.table("joints", is_default)) {
    Reader jr(r.source(), *joints, r.field("joints"));
    jr.only({kJointNames[0], kJointNames[1], kJointNames[2]});
    for (int i = 0; i < kDofPerFinger; ++i) {
      if (is_default || jr.has(kJointNames[i]))
        f.joints[i] = read_joint(jr.sub(kJointNames[i]), is_default ? nullptr : &f.joints[i]);
    }
  }
  if (auto links = r.table("links", is_default)) {
    Reader lr(r.source(), *links, r.field("links"));
    lr.only({kLinkNames[0], kLinkNames[1], kLinkNames[2]});
    for (int i = 0; i < kLinksPerFinger; ++i) {
      if (is_default || lr.has(kLinkNames[i]))
        f.links[i] = read_link(lr.sub(kLinkNames[i]), is_default ? nullptr : &f.links[i]);
    }
  }
  f.tip_radius = is_default ? r.number("tip_radius") : r.number_or("tip_radius", f.tip_radius);
  f.distal_coupling = r.number_or("distal_coupling", f.distal_coupling);
  f.friction = r.number_or("friction", f.friction);
}

Eigen::Isometry3d read_mount(const Reader& r) {
  Eigen::Vector3d p = r.vector3("position");
  const Eigen::Vector3d rpy =
      r.has("rpy_deg") ? Eigen::Vector3d(r.vector3("rpy_deg") * kDeg) : Eigen::Vector3d::Zero();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  // roll about x, then pitch about y, then yaw about z, all in the palm frame
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

std::string read_text(const std::filesystem::path& path) {
  TextFile file = read_text_file(path);
  if (!file.error.empty())
    throw ModelError(fmt::format("hand model {}: {}", path.string(), file.error));
  return std::move(file.text);
}

// The element of the array root[key] whose field `field` prints as `value` ("fingers", "name",
// "thumb" or "forms", "id", "2").
const toml::table* element_by(const toml::table& root, std::string_view key, std::string_view field,
                              std::string_view value) {
  const toml::array* arr = root[key].as_array();
  if (arr == nullptr) return nullptr;
  for (const toml::node& n : *arr) {
    const toml::table* t = n.as_table();
    if (t == nullptr) continue;
    const toml::node* f = t->get(field);
    if (f == nullptr) continue;
    if (auto s = f->value<std::string>(); s && *s == value) return t;
    if (auto i = f->value<std::int64_t>(); i && std::to_string(*i) == value) return t;
  }
  return nullptr;
}

// The line of the field that a model check names ("fingers[thumb].joints.abduction.lower_deg",
// "forms[2].id", "palm"): a finger's field is looked up in its own table, else in
// finger_defaults, from which it inherits it.
std::optional<std::size_t> field_line(const toml::table& root, std::string_view field) {
  auto line_of = [](const toml::node& n) {
    return static_cast<std::size_t>(n.source().begin.line);
  };
  const std::size_t open = field.find('[');
  const std::size_t close = field.find(']');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open) {
    const toml::node_view<const toml::node> n = toml::at_path(root, field);
    if (n) return line_of(*n.node());
    return std::nullopt;
  }
  const std::string_view array = field.substr(0, open);
  const std::string_view key = field.substr(open + 1, close - open - 1);
  const std::string_view rest =
      close + 1 < field.size() && field[close + 1] == '.' ? field.substr(close + 2) : "";
  const toml::table* element = element_by(root, array, array == "forms" ? "id" : "name", key);
  if (element == nullptr) return std::nullopt;
  if (rest.empty()) return line_of(*element);
  if (const auto own = toml::at_path(*element, rest)) return line_of(*own.node());
  if (array == "fingers")
    if (const auto inherited = toml::at_path(root, fmt::format("finger_defaults.{}", rest)))
      return line_of(*inherited.node());
  return line_of(*element);
}

}  // namespace

HandModel::HandModel(std::string name, PalmModel palm, std::vector<FingerModel> fingers,
                     std::vector<FingerForm> forms, double open_gap)
    : name_(std::move(name)),
      palm_(std::move(palm)),
      fingers_(std::move(fingers)),
      forms_(std::move(forms)),
      open_gap_(open_gap) {
  for (int i = 0; i < finger_count(); ++i) {
    if (fingers_[static_cast<std::size_t>(i)].is_thumb) {
      if (thumb_ >= 0) throw ModelError("hand model: fingers: more than one finger is a thumb");
      thumb_ = i;
    }
  }
  validate();
}

void HandModel::validate() const {
  auto fail = [](const std::string& what) { throw ModelError("hand model: " + what); };
  if (fingers_.size() < 2 || fingers_.size() > kMaxFingers)
    fail(fmt::format("fingers: expected 2 to {} fingers, found {}", kMaxFingers, fingers_.size()));
  if (thumb_ < 0) fail("fingers: no finger is marked as the thumb");
  if (!(open_gap_ > 0.0 && open_gap_ < 1.0))
    fail(fmt::format("open_gap: expected a distance in metres between 0 and 1, found {}",
                     open_gap_));
  if (!(palm_.mass > 0.0) || !(palm_.size.minCoeff() > 0.0))
    fail("palm: expected a positive mass and three positive edge lengths");
  std::set<std::string> names;
  for (const FingerModel& f : fingers_) {
    const std::string where = fmt::format("fingers[{}]", f.name);
    if (f.name.empty()) fail("fingers: a finger has no name");
    if (!names.insert(f.name).second) fail(where + ": the name is used twice");
    for (int j = 0; j < kDofPerFinger; ++j) {
      const JointLimits& l = f.joints[static_cast<std::size_t>(j)];
      const std::string jw = fmt::format("{}.joints.{}", where, kJointNames[j]);
      if (!(l.lower < l.upper))
        fail(fmt::format("{}.lower_deg: must be below upper_deg (found {:g} and {:g} deg)", jw,
                         l.lower / kDeg, l.upper / kDeg));
      if (l.lower < -std::numbers::pi || l.upper > std::numbers::pi)
        fail(fmt::format("{}.{}: limits must lie within -180 and 180 deg (found {:g} and {:g})", jw,
                         l.lower < -std::numbers::pi ? "lower_deg" : "upper_deg", l.lower / kDeg,
                         l.upper / kDeg));
      if (!(l.max_torque > 0.0)) fail(jw + ".max_torque: expected a positive torque in Nm");
      if (!(l.max_velocity > 0.0)) fail(jw + ".max_velocity_deg: expected a positive speed");
      if (l.armature < 0.0) fail(jw + ".armature: expected a non-negative inertia in kg m^2");
      if (l.damping < 0.0) fail(jw + ".damping: expected a non-negative damping in Nm s/rad");
    }
    for (int k = 0; k < kLinksPerFinger; ++k) {
      const LinkModel& l = f.links[static_cast<std::size_t>(k)];
      const std::string lw = fmt::format("{}.links.{}", where, kLinkNames[k]);
      if (!(l.length > 0.0 && l.length < 0.5)) fail(lw + ".length: expected 0 < length < 0.5 m");
      if (!(l.radius > 0.0 && l.radius < l.length + 0.05))
        fail(lw + ".radius: expected a positive radius in metres");
      if (!(l.mass > 0.0)) fail(lw + ".mass: expected a positive mass in kg");
      if (!(l.com >= 0.0 && l.com <= 1.0)) fail(lw + ".com: expected a fraction from 0 to 1");
      if (!(l.inertia.minCoeff() > 0.0)) fail(lw + ".inertia: expected three positive moments");
      // principal moments of a real body obey the triangle inequality
      const Eigen::Vector3d& i = l.inertia;
      if (i.x() + i.y() < i.z() * (1 - 1e-9) || i.y() + i.z() < i.x() * (1 - 1e-9) ||
          i.x() + i.z() < i.y() * (1 - 1e-9))
        fail(lw + ".inertia: the moments violate the triangle inequality (not a rigid body)");
    }
    if (!(f.tip_radius > 0.0 && f.tip_radius < 0.05))
      fail(fmt::format("{}.tip_radius: expected 0 < radius < 0.05 m, found {}", where,
                       f.tip_radius));
    if (!(f.distal_coupling > 0.0)) fail(where + ".distal_coupling: expected a positive ratio");
    if (!(f.friction > 0.0)) fail(where + ".friction: expected a positive coefficient");
  }
  if (forms_.empty()) fail("forms: at least one finger form is needed");
  std::set<int> ids;
  for (const FingerForm& form : forms_) {
    const std::string where = fmt::format("forms[{}]", form.id);
    if (!ids.insert(form.id).second) fail(where + ".id: the id is used twice");
    if (form.id != static_cast<int>(form.fingers.size()))
      fail(fmt::format("{}.id: a form's id is its number of fingers, but it lists {} fingers",
                       where, form.fingers.size()));
    if (form.fingers.size() < 2) fail(where + ": a form needs the thumb and at least one finger");
    if (form.fingers.front() != thumb_) fail(where + ": the thumb must come first");
    std::set<int> seen;
    for (int f : form.fingers) {
      if (f < 0 || f >= finger_count()) fail(where + ": a finger index is out of range");
      if (!seen.insert(f).second) fail(where + ": a finger is listed twice");
    }
  }
}

HandModel HandModel::from_toml(std::string_view text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ModelError(fmt::format("hand model {}:{}:{}: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  Reader r(source, root, "");
  if (r.has("open_distance"))
    r.fail("open_distance",
           "replaced by open_gap, the gap between the fingertips' surfaces (the paper's 120 mm): "
           "write open_gap = open_distance - 2 tip_radius");
  r.only({"name", "open_gap", "palm", "finger_defaults", "fingers", "forms"});
  std::string name = r.string("name");
  double open_gap = r.positive("open_gap");

  Reader palm_r = r.sub("palm");
  palm_r.only({"size", "mass"});
  PalmModel palm{palm_r.vector3("size"), palm_r.positive("mass")};

  Reader defaults_r = r.sub("finger_defaults");
  defaults_r.only({"joints", "links", "tip_radius", "distal_coupling", "friction"});
  FingerModel defaults;
  read_finger_body(defaults_r, defaults, true);

  const toml::node* fingers_node = root.get("fingers");
  const toml::array* fingers_arr = fingers_node != nullptr ? fingers_node->as_array() : nullptr;
  if (fingers_arr == nullptr || fingers_arr->empty())
    r.fail("fingers", "missing (expected [[fingers]] tables, the thumb among them)");
  std::vector<FingerModel> fingers;
  for (std::size_t i = 0; i < fingers_arr->size(); ++i) {
    const toml::table* t = (*fingers_arr)[i].as_table();
    if (t == nullptr) r.fail("fingers", fmt::format("element {} is not a table", i));
    Reader fr(source, *t, fmt::format("fingers[{}]", i));
    fr.only({"name", "thumb", "position", "rpy_deg", "joints", "links", "tip_radius",
             "distal_coupling", "friction"});
    FingerModel f = defaults;
    f.name = fr.string("name");
    for (const FingerModel& other : fingers)
      if (other.name == f.name) fr.fail("name", fmt::format("'{}' names two fingers", f.name));
    f.is_thumb = fr.boolean_or("thumb", false);
    f.palm_T_base = read_mount(fr);
    read_finger_body(fr, f, false);
    fingers.push_back(std::move(f));
  }

  const toml::node* forms_node = root.get("forms");
  const toml::array* forms_arr = forms_node != nullptr ? forms_node->as_array() : nullptr;
  if (forms_arr == nullptr || forms_arr->empty())
    r.fail("forms", "missing (expected [[forms]] tables with id and fingers)");
  std::vector<FingerForm> forms;
  for (std::size_t i = 0; i < forms_arr->size(); ++i) {
    const toml::table* t = (*forms_arr)[i].as_table();
    if (t == nullptr) r.fail("forms", fmt::format("element {} is not a table", i));
    Reader fr(source, *t, fmt::format("forms[{}]", i));
    fr.only({"id", "fingers"});
    FingerForm form;
    const toml::node* id = t->get("id");
    if (id == nullptr || !id->is_integer()) fr.fail("id", "expected an integer (2, 3 or 5)");
    const std::int64_t id_value = id->as_integer()->get();
    if (id_value < 2 || id_value > kMaxFingers)
      fr.fail("id", fmt::format("expected the form's number of fingers, from 2 to {}, found {}",
                                kMaxFingers, id_value));
    form.id = static_cast<int>(id_value);
    for (std::size_t k = 0; k < forms.size(); ++k)
      if (forms[k].id == form.id)
        fr.fail("id",
                fmt::format("the id {} is used twice (also at {}:{}: forms[{}])", form.id, source,
                            (*forms_arr)[k].as_table()->get("id")->source().begin.line, k));
    const toml::node* list = t->get("fingers");
    if (list == nullptr || !list->is_array())
      fr.fail("fingers", "expected an array of finger names");
    for (const toml::node& n : *list->as_array()) {
      auto fname = n.value<std::string>();
      if (!fname) fr.fail("fingers", "expected finger names (strings)");
      auto it = std::find_if(fingers.begin(), fingers.end(),
                             [&](const FingerModel& f) { return f.name == *fname; });
      if (it == fingers.end()) fr.fail("fingers", fmt::format("no finger is called '{}'", *fname));
      form.fingers.push_back(static_cast<int>(it - fingers.begin()));
    }
    forms.push_back(std::move(form));
  }

  try {
    return HandModel(std::move(name), palm, std::move(fingers), std::move(forms), open_gap);
  } catch (const ModelError& e) {
    // the constructor's checks do not know the file; say which file it was
    std::string msg = e.what();
    const std::string prefix = "hand model: ";
    if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
    const std::optional<std::size_t> line = field_line(root, msg.substr(0, msg.find(": ")));
    if (line) throw ModelError(fmt::format("hand model {}:{}: {}", source, *line, msg));
    throw ModelError(fmt::format("hand model {}: {}", source, msg));
  }
}

HandModel HandModel::from_file(const std::filesystem::path& path) {
  return from_toml(read_text(path), path.string());
}

int HandModel::finger_index(std::string_view name) const {
  for (int i = 0; i < finger_count(); ++i)
    if (fingers_[static_cast<std::size_t>(i)].name == name) return i;
  throw ModelError(fmt::format("hand model {}: no finger is called '{}'", name_, name));
}

double HandModel::open_half_width(int f) const noexcept {
  return 0.5 * open_gap_ + fingers_[static_cast<std::size_t>(f)].tip_radius;
}

bool HandModel::has_form(int id) const noexcept {
  return std::any_of(forms_.begin(), forms_.end(),
                     [id](const FingerForm& f) { return f.id == id; });
}

const FingerForm& HandModel::form(int id) const {
  for (const FingerForm& f : forms_)
    if (f.id == id) return f;
  std::string list;
  for (const FingerForm& f : forms_)
    list += fmt::format("{}{}", list.empty() ? "" : ", ", f.id);
  throw ConfigError(fmt::format("form: expected one of {} fingers, found {}", list, id));
}

double HandModel::total_mass() const noexcept {
  double m = palm_.mass;
  for (const FingerModel& f : fingers_)
    for (const LinkModel& l : f.links)
      m += l.mass;
  return m;
}

}  // namespace graspctl
