#include "protocol/object_catalogue.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "controller/text_file.hpp"
#include "controller/toml_names.hpp"
#include "protocol/data_files.hpp"

namespace graspctl {
namespace {

constexpr double kMm = 1e-3;
constexpr double kDeg = std::numbers::pi / 180.0;

// reads the fields of one TOML table; every error names the file, line and field
class Fields {
 public:
  Fields(std::string_view source, const toml::table& table, std::string path)
      : source_(source), table_(table), path_(std::move(path)) {}

  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    const toml::node* node = key.empty() ? nullptr : table_.get(key);
    const auto& region = node != nullptr ? node->source() : table_.source();
    throw ConfigError(fmt::format("object catalogue {}:{}: {}: {}", source_, region.begin.line,
                                  key.empty() ? path_ : fmt::format("{}.{}", path_, key), what));
  }
  bool has(std::string_view key) const { return table_.contains(key); }

  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& [key, node] : table_) {
      if (std::find(known.begin(), known.end(), key.str()) != known.end()) continue;
      std::string list;
      for (auto k : known)
        list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
      throw ConfigError(
          fmt::format("object catalogue {}:{}: {}.{}: unknown field (expected one of: {})", source_,
                      node.source().begin.line, path_, key.str(), list));
    }
  }
  std::string string(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing (expected a string)");
    if (auto v = node->value<std::string>()) return *v;
    fail(key, "expected a string");
  }
  double number(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing (expected a number)");
    const TomlNumber v = toml_number(*node);
    if (!v.problem.empty()) fail(key, v.problem);
    return v.value;
  }
  double positive(std::string_view key) const {
    const double v = number(key);
    if (v <= 0.0) fail(key, fmt::format("expected a positive number, found {}", v));
    // a size in mm or a mass in g of an object a hand can hold: far below these
    constexpr double kLargest = 1e4;
    if (v > kLargest) fail(key, fmt::format("expected at most {:g}, found {:g}", kLargest, v));
    return v;
  }
  std::vector<double> numbers(std::string_view key, std::size_t min_n, std::size_t max_n) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, fmt::format("missing (expected an array of {} numbers)", min_n));
    const toml::array* arr = node->as_array();
    if (arr == nullptr || arr->size() < min_n || arr->size() > max_n)
      fail(key, min_n == max_n
                    ? fmt::format("expected an array of {} numbers", min_n)
                    : fmt::format("expected an array of {} to {} numbers", min_n, max_n));
    std::vector<double> out;
    for (const auto& e : *arr) {
      const TomlNumber v = toml_number(e);
      if (!v.problem.empty()) fail(key, fmt::format("element {}: {}", out.size(), v.problem));
      out.push_back(v.value);
    }
    return out;
  }
  const toml::table& raw() const { return table_; }
  Fields sub(const toml::table& table, const std::string& key) const {
    return Fields(source_, table, fmt::format("{}.{}", path_, key));
  }

 private:
  std::string_view source_;
  const toml::table& table_;
  std::string path_;
};

Shape parse_shape(const Fields& f) {
  const std::string s = f.string("shape");
  if (s == "cylinder") return Shape::kCylinder;
  if (s == "box") return Shape::kBox;
  if (s == "sphere") return Shape::kSphere;
  if (s == "capsule") return Shape::kCapsule;
  f.fail("shape", fmt::format("expected cylinder, box, sphere or capsule, found \"{}\"", s));
}

// the part's size from its dimension fields, and its total height along its own z [m]
ObjectPart read_dimensions(const Fields& f, double& extent_z) {
  ObjectPart part;
  part.shape = parse_shape(f);
  switch (part.shape) {
    case Shape::kCylinder:
    case Shape::kCapsule: {
      const double r = 0.5 * f.positive("diameter_mm") * kMm;
      const double h = f.positive("height_mm") * kMm;
      if (part.shape == Shape::kCapsule && h <= 2.0 * r)
        f.fail("height_mm", "a capsule must be taller than its diameter");
      // a capsule's height counts its two caps; ODE's length is the straight part
      part.size = {r, r, part.shape == Shape::kCapsule ? h - 2.0 * r : h};
      extent_z = h;
      break;
    }
    case Shape::kBox: {
      const auto v = f.numbers("size_mm", 3, 3);
      for (double e : v)
        if (e <= 0.0) f.fail("size_mm", "every edge must be positive");
      part.size = Eigen::Vector3d(v[0], v[1], v[2]) * kMm;
      extent_z = part.size.z();
      break;
    }
    case Shape::kSphere: {
      const double r = 0.5 * f.positive("diameter_mm") * kMm;
      part.size = {r, r, r};
      extent_z = 2.0 * r;
      break;
    }
  }
  return part;
}

// corners of a part's bounding box in the object's base frame
Eigen::AlignedBox3d part_bounds(const ObjectPart& p) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (p.shape) {
    case Shape::kBox:
      half = 0.5 * p.size;
      break;
    case Shape::kSphere:
      half = Eigen::Vector3d::Constant(p.size.x());
      break;
    case Shape::kCylinder:
      half = {p.size.x(), p.size.x(), 0.5 * p.size.z()};
      break;
    case Shape::kCapsule:
      half = {p.size.x(), p.size.x(), 0.5 * p.size.z() + p.size.x()};
      break;
  }
  Eigen::AlignedBox3d box;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                 (c & 4) ? half.z() : -half.z());
    box.extend(p.base_T_part * corner);
  }
  return box;
}

ObjectModel read_object(const Fields& f, std::size_t index) {
  ObjectModel o;
  f.only({"id", "description", "mass_g", "friction", "colour", "grasp_height_mm", "grasp_width_mm",
          "shape", "diameter_mm", "height_mm", "size_mm", "parts"});
  o.id = f.string("id");
  if (o.id.empty() ||
      o.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
    f.fail("id", fmt::format("expected lowercase letters, digits and _, found \"{}\"", o.id));
  o.description = f.has("description") ? f.string("description") : o.id;
  o.mass = f.positive("mass_g") * 1e-3;
  o.friction = f.number("friction");
  if (o.friction <= 0.0 || o.friction > 3.0)
    f.fail("friction", fmt::format("expected a coefficient in (0, 3], found {}", o.friction));
  const auto rgb = f.numbers("colour", 3, 4);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    if (rgb[i] < 0.0 || rgb[i] > 1.0) f.fail("colour", "expected components between 0 and 1");
    o.colour[i] = static_cast<float>(rgb[i]);
  }
  const bool has_shape = f.has("shape");
  const bool has_parts = f.has("parts");
  if (has_shape == has_parts)
    f.fail("", "expected either a shape (with its dimensions) or a list of parts, not both");
  if (has_shape) {
    double extent = 0.0;
    ObjectPart part = read_dimensions(f, extent);
    part.base_T_part.translation() = Eigen::Vector3d(0, 0, 0.5 * extent);
    o.parts.push_back(part);
  } else {
    const toml::array* parts = f.raw().get("parts")->as_array();
    if (parts == nullptr || parts->empty() || !parts->is_array_of_tables())
      f.fail("parts", "expected a non-empty array of tables ([[objects.parts]])");
    for (std::size_t i = 0; i < parts->size(); ++i) {
      const Fields pf = f.sub(*(*parts)[i].as_table(), fmt::format("parts[{}]", i));
      pf.only({"shape", "diameter_mm", "height_mm", "size_mm", "position_mm", "rpy_deg"});
      double extent = 0.0;
      ObjectPart part = read_dimensions(pf, extent);
      const auto pos = pf.numbers("position_mm", 3, 3);
      part.base_T_part.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]) * kMm;
      if (pf.has("rpy_deg")) {
        const auto rpy = pf.numbers("rpy_deg", 3, 3);
        part.base_T_part.linear() = (Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
      }
      o.parts.push_back(part);
    }
  }
  // the object stands on the table: its lowest point is the base frame's origin height
  Eigen::AlignedBox3d bounds;
  for (const ObjectPart& p : o.parts)
    bounds.extend(part_bounds(p));
  if (std::abs(bounds.min().z()) > 1e-4) {
    const std::string what =
        fmt::format("the lowest point must be at z = 0 (on the table), found {:.1f} mm",
                    bounds.min().z() / kMm);
    if (!has_parts) f.fail("shape", what);
    // named at the part that holds the lowest point
    std::size_t lowest = 0;
    for (std::size_t i = 1; i < o.parts.size(); ++i)
      if (part_bounds(o.parts[i]).min().z() < part_bounds(o.parts[lowest]).min().z()) lowest = i;
    const toml::array& parts = *f.raw().get("parts")->as_array();
    f.sub(*parts[lowest].as_table(), fmt::format("parts[{}]", lowest)).fail("position_mm", what);
  }
  o.height = bounds.max().z();
  o.grasp_width = f.has("grasp_width_mm") ? f.positive("grasp_width_mm") * kMm
                                          : bounds.max().x() - bounds.min().x();
  o.own_grasp_height = f.has("grasp_height_mm");
  o.grasp_height = o.own_grasp_height ? f.positive("grasp_height_mm") * kMm
                                      : std::min(o.height * 2.0 / 3.0, o.height - 0.010);
  if (o.grasp_height > o.height)
    f.fail("grasp_height_mm", fmt::format("above the object's top ({:.1f} mm)", o.height / kMm));
  if (o.grasp_height <= 0.0) o.grasp_height = 0.5 * o.height;
  (void)index;
  return o;
}

}  // namespace

const char* to_string(Shape shape) noexcept {
  switch (shape) {
    case Shape::kCylinder:
      return "cylinder";
    case Shape::kBox:
      return "box";
    case Shape::kSphere:
      return "sphere";
    case Shape::kCapsule:
      return "capsule";
  }
  return "unknown";
}

ObjectCatalogue::ObjectCatalogue(std::vector<ObjectModel> objects) : objects_(std::move(objects)) {
  if (objects_.empty()) throw ConfigError("object catalogue: it lists no objects");
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (objects_[i].id == objects_[j].id)
        throw ConfigError(
            fmt::format("object catalogue: the id \"{}\" is used twice", objects_[i].id));
    }
    if (objects_[i].parts.empty())
      throw ConfigError(fmt::format("object catalogue: {} has no parts", objects_[i].id));
  }
}

ObjectCatalogue ObjectCatalogue::from_toml(std::string_view text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(
        fmt::format("object catalogue {}:{}: {}", source, e.source().begin.line, e.description()));
  }
  const Fields top(source, root, "");
  top.only({"objects"});
  const toml::array* list = root.get("objects") ? root.get("objects")->as_array() : nullptr;
  if (list == nullptr || list->empty() || !list->is_array_of_tables())
    throw ConfigError(fmt::format(
        "object catalogue {}:1: objects: missing (expected a list of [[objects]] tables)", source));
  std::vector<ObjectModel> objects;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const Fields f(source, *(*list)[i].as_table(), fmt::format("objects[{}]", i));
    objects.push_back(read_object(f, i));
    for (std::size_t j = 0; j + 1 < objects.size(); ++j) {
      if (objects[j].id == objects.back().id)
        f.fail("id", fmt::format("\"{}\" is used twice", objects[j].id));
    }
  }
  return ObjectCatalogue(std::move(objects));
}

ObjectCatalogue ObjectCatalogue::from_file(const std::filesystem::path& path) {
  const TextFile file = read_text_file(path);
  if (!file.error.empty())
    throw ConfigError(fmt::format("object catalogue {}: {}", path.string(), file.error));
  return from_toml(file.text, path.string());
}

const ObjectCatalogue& ObjectCatalogue::default_catalogue() {
  static const ObjectCatalogue kCatalogue = from_file(data_dir() / "objects.toml");
  return kCatalogue;
}

bool ObjectCatalogue::contains(std::string_view id) const noexcept {
  return std::any_of(objects_.begin(), objects_.end(),
                     [&](const ObjectModel& o) { return o.id == id; });
}

const ObjectModel& ObjectCatalogue::get(std::string_view id) const {
  for (const ObjectModel& o : objects_)
    if (o.id == id) return o;
  std::string ids;
  for (const ObjectModel& o : objects_)
    ids += fmt::format("{}{}", ids.empty() ? "" : ", ", o.id);
  throw ConfigError(fmt::format("unknown object \"{}\" (the catalogue has: {})", id, ids));
}

ExpectedObject expected_object(const ObjectModel& object) noexcept {
  ExpectedObject expected;
  expected.radius = 0.5 * object.grasp_width;
  expected.height = object.height;
  expected.grasp_height = object.grasp_height;
  expected.own_grasp_height = object.own_grasp_height;
  expected.ball = object.parts.size() == 1 && object.parts.front().shape == Shape::kSphere;
  return expected;
}

}  // namespace graspctl
