#include "controller/grasp_plan.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "controller/approach_clearance.hpp"
#include "controller/errors.hpp"
#include "controller/kinematics.hpp"

namespace graspctl {
namespace {

// a fingertip must reach its point closer than this [m]
constexpr double kIkTolerance = 1e-7;
// candidate grasp depths searched: from the palm to the fingers' reach [m]
constexpr double kDepthMin = 0.02;
constexpr double kDepthMax = 0.11;
constexpr double kDepthStep = 0.001;
// the grasp height the clearance rule chooses is found to this [m]
constexpr double kHeightTolerance = 1e-4;

// damped least squares on the fingertip position within joint limits: the posture that brings
// the fingertip nearest to target, and how near it got
struct IkResult {
  Eigen::Vector3d q;
  double error;
};

// damped least squares from one start
IkResult solve_ik_from(const FingerModel& f, const Eigen::Vector3d& target, Eigen::Vector3d q) {
  double lambda = 1e-4;
  double err = (target - fingertip_position(f, q)).norm();
  for (int it = 0; it < 100 && err >= kIkTolerance; ++it) {
    const Eigen::Vector3d e = target - fingertip_position(f, q);
    const Eigen::Matrix3d j = fingertip_jacobian(f, q);
    const Eigen::Matrix3d a = j.transpose() * j + lambda * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d next = clamp_to_joint_limits(f, q + a.ldlt().solve(j.transpose() * e));
    const double next_err = (target - fingertip_position(f, next)).norm();
    if (next_err < err) {
      q = next;
      err = next_err;
      lambda = std::max(lambda * 0.3, 1e-9);
    } else {
      lambda *= 10.0;
      if (lambda > 1e3) break;
    }
  }
  return {q, err};
}

// the posture nearest to target from a warm start, else from a few starts across the range (the
// medial limits rule out the elbow-back branch; the starts only make the search robust against
// joint limits met on the way)
IkResult solve_ik(const FingerModel& f, const Eigen::Vector3d& target,
                  const Eigen::Vector3d* warm = nullptr) {
  if (warm != nullptr) {
    IkResult r = solve_ik_from(f, target, *warm);
    if (r.error < kIkTolerance * 10) return r;
  }
  IkResult best{Eigen::Vector3d::Zero(), std::numeric_limits<double>::infinity()};
  for (double s1 : {0.15, 0.5}) {
    for (double s2 : {0.15, 0.5}) {
      Eigen::Vector3d q;
      for (int j = 0; j < kDofPerFinger; ++j) {
        const JointLimits& l = f.joints[static_cast<std::size_t>(j)];
        const double s = j == 0 ? 0.5 : (j == 1 ? s1 : s2);
        q(j) = l.lower + s * (l.upper - l.lower);
      }
      const IkResult r = solve_ik_from(f, target, q);
      if (r.error < best.error) best = r;
      if (best.error < kIkTolerance * 10) return best;
    }
  }
  return best;
}

// every point of the straight segment is reachable within the limits
bool segment_reachable(const FingerModel& f, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                       Eigen::Vector3d& q_from, Eigen::Vector3d& q_to) {
  constexpr int kSamples = 6;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  for (int i = 0; i <= kSamples; ++i) {
    const double s = static_cast<double>(i) / kSamples;
    const IkResult r = solve_ik(f, from + s * (to - from), i == 0 ? nullptr : &q);
    if (r.error > 1e-5) return false;
    q = r.q;
    if (i == 0) q_from = r.q;
    if (i == kSamples) q_to = r.q;
  }
  return true;
}

// How far past its grasp point a finger can still follow its straight line, up to cap [m].
double line_reserve(const FingerModel& f, const Eigen::Vector3d& open, const Eigen::Vector3d& grasp,
                    const Eigen::Vector3d& q_grasp, double cap) {
  constexpr double kStep = 0.002;
  const Eigen::Vector3d dir = (grasp - open).normalized();
  Eigen::Vector3d q = q_grasp;
  double s = 0.0;
  while (s + kStep <= cap + 1e-12) {
    const IkResult r = solve_ik(f, grasp + (s + kStep) * dir, &q);
    if (r.error > 1e-5) break;
    q = r.q;
    s += kStep;
  }
  return s;
}

[[noreturn]] void fail(const std::string& what) {
  throw ConfigError("grasp plan: " + what);
}

}  // namespace

PlanParams plan_params(const ControllerParams& params) noexcept {
  PlanParams p;
  p.across_margin = params.across_margin;
  p.clearance = params.plan_clearance;
  p.tip_gap = params.tip_gap;
  p.depth_spread = params.depth_spread;
  p.fan_angle = params.fan_angle;
  p.fan_spacing = params.safe_distance;
  p.least_grasp_fraction = params.least_grasp_fraction;
  return p;
}

FingerMatrix GraspPlan::open_posture() const noexcept {
  FingerMatrix q = FingerMatrix::Zero();
  for (int f = 0; f < finger_count; ++f)
    q.col(f) = fingers[static_cast<std::size_t>(f)].q_open;
  return q;
}

Eigen::Vector3d GraspPlan::trajectory_point(int f, double s) const noexcept {
  const FingerPlan& p = fingers[static_cast<std::size_t>(f)];
  return p.open_point + s * (p.grasp_point - p.open_point);
}

Eigen::Vector3d GraspPlan::to_object(const Eigen::Vector3d& palm_p) const noexcept {
  return object_T_palm * palm_p;
}

namespace {

// One finger's candidate: the line across it closes along, at one depth below the palm.
struct Option {
  double depth;
  Eigen::Vector3d open, grasp, q_open, q_grasp;
  double reserve = 0.0;  // how far past the grasp point the finger can follow its line [m]
};

void check_object(const ExpectedObject& object) {
  if (!(object.radius > 0.0 && object.radius < 0.2))
    fail(fmt::format("object radius: expected 0 < radius < 0.2 m, found {}", object.radius));
  if (!(object.height > 0.0 && object.height < 2.0))
    fail(fmt::format("object height: expected 0 < height < 2 m, found {}", object.height));
  if (!(object.grasp_height > 0.0 && object.grasp_height <= object.height))
    fail(fmt::format("object grasp_height: expected 0 < grasp_height <= height ({} m), found {}",
                     object.height, object.grasp_height));
}

// The best of the depths offered: one where the approach clears before one where it does not;
// among the clear, the one where the fingers can follow their lines farthest; among the others,
// the one that clears most; the first of equals.
class DepthChoice {
 public:
  // offers a depth; true when it is the best so far
  bool offer(bool clear, double reserve, double clearance) noexcept {
    const bool better = clear != clear_
                            ? clear
                            : (clear ? reserve > reserve_ + 1e-9 : clearance > clearance_ + 1e-9);
    if (better) {
      clear_ = clear;
      reserve_ = reserve;
      clearance_ = clearance;
    }
    return better;
  }

 private:
  bool clear_ = false;
  double reserve_ = -1.0;
  double clearance_ = -std::numeric_limits<double>::infinity();
};

// The steps of plan_grasp, in the order they run, over the state they build up.
class Planner {
 public:
  Planner(const HandModel& model, int form_id, Approach approach, const ExpectedObject& object,
          const PlanParams& params)
      : model_(model),
        form_id_(form_id),
        approach_(approach),
        object_(object),
        p_(params),
        form_(model.form(form_id)),
        thumb_(form_.fingers.front()),
        grasp_height_(object.grasp_height) {}

  GraspPlan run() {
    check_object(object_);
    start_plan();
    place_centre();
    plan_lateral_lines();
    collect_options();
    plan_.grasp_depth = approach_ == Approach::kTop ? choose_top_depth() : choose_side_depth();
    check_depth_spread();
    fill_fingers();
    plan_.object.grasp_height = grasp_height_;
    place_palm();
    check_clearances();
    measure_exposure();
    fill_top_view();
    return plan_;
  }

 private:
  const FingerModel& finger(int f) const { return model_.fingers()[static_cast<std::size_t>(f)]; }
  const std::vector<Option>& options(int f) const { return options_[static_cast<std::size_t>(f)]; }

  void start_plan() {
    plan_.form_id = form_id_;
    plan_.approach = approach_;
    plan_.object = object_;
    plan_.finger_count = model_.finger_count();
    plan_.form_size = static_cast<int>(form_.fingers.size());
    for (int k = 0; k < plan_.form_size; ++k)
      plan_.form[static_cast<std::size_t>(k)] = form_.fingers[static_cast<std::size_t>(k)];
  }

  // the object's centre sits between the thumb and the other fingers along x, and across (palm
  // y) at the middle of the non-thumb fingers, which fan out around it
  void place_centre() {
    double x_fingers = 0.0;
    double y_fingers = 0.0;
    for (int k = 1; k < plan_.form_size; ++k) {
      x_fingers += finger(form_.fingers[static_cast<std::size_t>(k)]).palm_T_base.translation().x();
      y_fingers += finger(form_.fingers[static_cast<std::size_t>(k)]).palm_T_base.translation().y();
    }
    x_fingers /= plan_.form_size - 1;
    y_fingers /= plan_.form_size - 1;
    x_c_ = 0.5 * (finger(thumb_).palm_T_base.translation().x() + x_fingers);
    y_c_ = y_fingers;
    if (0.5 * model_.open_gap() - object_.radius < p_.clearance)
      fail(
          fmt::format("object radius: {:.1f} mm is too large for the {:.0f} mm opening of form {} "
                      "(the open fingertips need {:.0f} mm of clearance)",
                      object_.radius * 1e3, model_.open_gap() * 1e3, form_id_, p_.clearance * 1e3));
  }

  // non-thumb fingers in the order of their base y, then their fan angles about the closing axis
  void plan_lateral_lines() {
    others_.assign(form_.fingers.begin() + 1, form_.fingers.end());
    std::sort(others_.begin(), others_.end(), [&](int a, int b) {
      return finger(a).palm_T_base.translation().y() < finger(b).palm_T_base.translation().y();
    });
    const int m = static_cast<int>(others_.size());
    for (int i = 0; i < m; ++i) {
      const int f = others_[static_cast<std::size_t>(i)];
      const double reach = object_.radius + finger(f).tip_radius;
      if (approach_ == Approach::kTop) {
        const double step = 2.0 * std::asin(std::min(1.0, p_.fan_spacing / (2.0 * reach)));
        const double phi = std::clamp((i - 0.5 * (m - 1)) * step, -p_.fan_angle, p_.fan_angle);
        lateral_[static_cast<std::size_t>(f)] = y_c_ + reach * std::sin(phi);
      } else {
        // side: each finger meets the upright object at its own height
        lateral_[static_cast<std::size_t>(f)] = finger(f).palm_T_base.translation().y();
      }
    }
    if (approach_ == Approach::kTop && m >= 2) spread_parallel_lines();
    // the thumb opposes the fingers' middle in both approaches, so that its force and theirs
    // meet on one line and make no couple (from the side, a thumb on its own base's line met
    // the stick 10 mm below the index and tilted it as it pushed)
    lateral_[static_cast<std::size_t>(thumb_)] = y_c_;
  }

  // the lines are parallel, so adjacent fingertips stay as far apart across them as the lines
  // are: at least two tip radii and p_.tip_gap, else they touch from the open posture on (four
  // fingers fanned 30 mm apart round the 50 mm bottle were 14.5 mm apart across). Where the fan
  // is closer, the lines are spread evenly instead, as far as the fan's widest angle allows.
  void spread_parallel_lines() {
    const int m = static_cast<int>(others_.size());
    double closest = std::numeric_limits<double>::infinity();
    double widest_tip = 0.0;
    for (int i = 0; i < m; ++i) {
      const int f = others_[static_cast<std::size_t>(i)];
      widest_tip = std::max(widest_tip, finger(f).tip_radius);
      if (i > 0)
        closest = std::min(
            closest,
            lateral_[static_cast<std::size_t>(f)] -
                lateral_[static_cast<std::size_t>(others_[static_cast<std::size_t>(i - 1)])]);
    }
    const double wanted = 2.0 * widest_tip + p_.tip_gap;
    if (closest < wanted) {
      const double span = 2.0 * (object_.radius + widest_tip) * std::sin(p_.fan_angle);
      const double spacing = std::min(wanted, span / (m - 1));
      for (int i = 0; i < m; ++i)
        lateral_[static_cast<std::size_t>(others_[static_cast<std::size_t>(i)])] =
            y_c_ + (i - 0.5 * (m - 1)) * spacing;
    }
  }

  // top: the cross-section lies in the palm's x-y plane at depth d; side: the object's axis runs
  // along palm y at depth d, the cross-section in the x-z plane
  std::optional<double> grasp_x(int f, double lat) const {
    const double reach = object_.radius + finger(f).tip_radius;
    const double off = approach_ == Approach::kTop ? lat - y_c_ : 0.0;
    if (std::abs(off) > reach * std::sin(p_.fan_angle) + 1e-9) return std::nullopt;
    const double along = std::sqrt(reach * reach - off * off);
    return f == thumb_ ? x_c_ - along : x_c_ + along;
  }

  // per finger: the line across that it closes along (the planned one, else the nearest towards
  // its own base that it can reach) and every depth at which it reaches the whole trajectory
  void collect_options() {
    // from the side the palm stays clear of the object's surface; from the top the clearance rule
    // keeps it above the object's top (choose_top_depth)
    min_depth_ = approach_ == Approach::kTop ? kDepthMin : object_.radius + p_.clearance;
    for (int f : form_.fingers) {
      const FingerModel& fin = finger(f);
      auto& found = options_[static_cast<std::size_t>(f)];
      const double half_open = model_.open_half_width(f);
      const double x_open = f == thumb_ ? x_c_ - half_open : x_c_ + half_open;
      const double base_y = fin.palm_T_base.translation().y();
      const double planned = lateral_[static_cast<std::size_t>(f)];
      for (int t = 0; t <= 10 && found.empty(); ++t) {
        const double lat = planned + 0.1 * t * (base_y - planned);
        const std::optional<double> gx = grasp_x(f, lat);
        if (!gx) continue;
        for (double d = kDepthMin; d <= kDepthMax + 1e-12; d += kDepthStep) {
          Option o{d, Eigen::Vector3d(x_open, lat, d), Eigen::Vector3d(*gx, lat, d), {}, {}};
          // the open point is the hardest to reach (the finger nearly straight): try it alone
          if (solve_ik(fin, o.open).error > 1e-5) continue;
          if (!segment_reachable(fin, o.open, o.grasp, o.q_open, o.q_grasp)) continue;
          if (d >= min_depth_ - 1e-9)
            o.reserve = line_reserve(fin, o.open, o.grasp, o.q_grasp, 2.0 * half_open);
          found.push_back(o);
        }
      }
      if (found.empty())
        fail(
            fmt::format("form {}, {} grasp: finger {} cannot reach any trajectory from the open "
                        "posture to the object's surface within its joint limits",
                        form_id_, to_string(approach_), fin.name));
    }
  }

  // finger f's option nearest to depth d
  const Option& nearest(int f, double d) const {
    const auto& o = options(f);
    return *std::min_element(o.begin(), o.end(), [&](const Option& a, const Option& b) {
      return std::abs(a.depth - d) < std::abs(b.depth - d);
    });
  }

  // from the top, an option this far below the reference touches the object grasped at height
  // gh so low that its tip meets the table
  bool into_table(int f, const Option& o, double d, double gh) const {
    return approach_ == Approach::kTop &&
           o.depth - d > gh - finger(f).tip_radius - p_.clearance - 1e-6;
  }

  // the controller takes up an error of the object's position along the lines (the paper's 60 -
  // 15 = 45 mm), as far as the drawn fingers can follow them past their grasp points: a depth
  // is as good as the finger that can follow its line least far there
  double least_reserve(double d, double spread, double gh) const {
    double least = std::numeric_limits<double>::infinity();
    for (int f : form_.fingers) {
      const Option& n = nearest(f, d);
      if (std::abs(n.depth - d) > spread + 1e-9 || into_table(f, n, d, gh)) return -1.0;
      least = std::min(least, n.reserve);
    }
    return least;
  }

  // the error the grasp is planned to absorb, and the expected object widened by it
  WidenedObject widened() const {
    WidenedObject w;
    w.radius = object_.radius;
    w.height = object_.height;
    w.ball = object_.ball;
    w.error = Eigen::Vector2d(0.5 * model_.open_gap() - object_.radius, p_.across_margin);
    return w;
  }

  // the palm's pose in the object frame with the cross-section at depth d grasped at height gh
  Eigen::Isometry3d palm_pose(double d, double gh) const {
    Eigen::Matrix3d r;
    if (approach_ == Approach::kTop) {
      r.col(0) = Eigen::Vector3d::UnitX();
      r.col(1) = -Eigen::Vector3d::UnitY();
      r.col(2) = -Eigen::Vector3d::UnitZ();
    } else {
      r.col(0) = Eigen::Vector3d::UnitX();
      r.col(1) = -Eigen::Vector3d::UnitZ();
      r.col(2) = Eigen::Vector3d::UnitY();
    }
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = Eigen::Vector3d(0.0, 0.0, gh) - r * Eigen::Vector3d(x_c_, y_c_, d);
    return t;
  }

  // the hand's parts but the pads at the open postures nearest depth d (the parked fingers at
  // theirs), in the palm frame
  std::vector<HandPart> parts_at(double d) const {
    FingerMatrix q = FingerMatrix::Zero();
    for (int f = 0; f < model_.finger_count(); ++f) {
      const bool in_form =
          std::find(form_.fingers.begin(), form_.fingers.end(), f) != form_.fingers.end();
      q.col(f) = in_form ? nearest(f, d).q_open : parked_posture(finger(f));
    }
    return hand_parts(model_, q);
  }

  static std::vector<HandPart> moved(std::vector<HandPart> parts, const Eigen::Isometry3d& t) {
    for (HandPart& p : parts) {
      p.a = t * p.a;
      p.b = t * p.b;
    }
    return parts;
  }

  Clearance clearance_at(const std::vector<HandPart>& palm_parts, double d, double gh) const {
    return least_clearance(moved(palm_parts, palm_pose(d, gh)), widened(), approach_);
  }

  // the grasp heights a top grasp may take: from the object's own (or the least fraction of its
  // height) to where the fingertip pads still lie wholly below its top
  std::pair<double, double> height_range() const {
    double widest_tip = 0.0;
    for (int f : form_.fingers)
      widest_tip = std::max(widest_tip, finger(f).tip_radius);
    const double high = std::max(object_.height - widest_tip, 0.5 * object_.height);
    if (object_.own_grasp_height)
      return {object_.grasp_height, std::max(object_.grasp_height, high)};
    const double low =
        std::max(p_.least_grasp_fraction * object_.height, widest_tip + p_.clearance);
    return {std::min(low, high), high};
  }

  // from the top the hand rises with the grasp height, so its clearance never falls as the
  // height grows: the lowest height in the range at which the rule holds, else the highest
  double lowest_clear_height(const std::vector<HandPart>& parts, double d) const {
    auto [low, high] = height_range();
    if (clearance_at(parts, d, low).clearance >= p_.clearance) return low;
    if (clearance_at(parts, d, high).clearance < p_.clearance) return high;
    while (high - low > kHeightTolerance) {
      const double mid = 0.5 * (low + high);
      (clearance_at(parts, d, mid).clearance >= p_.clearance ? high : low) = mid;
    }
    return high;
  }

  // top: each finger touches the upright object within depth_spread of a common reference. Of
  // the references every finger serves, those where the approach clears the widened object at
  // the lowest grasp height that allows it; of them the one where the fingers can follow their
  // lines farthest (the shallowest of equals). Where none clears, the one that clears it most.
  // Where no depth serves every finger, the middle of their reachable depths, which
  // check_depth_spread then refuses naming grasp_height.
  double choose_top_depth() {
    std::vector<double> middles;
    for (int f : form_.fingers) {
      const auto& o = options(f);
      middles.push_back(0.5 * (o.front().depth + o.back().depth));
    }
    std::sort(middles.begin(), middles.end());
    double depth = middles[middles.size() / 2];
    grasp_height_ = height_range().second;
    DepthChoice best;
    for (double d = kDepthMin; d <= kDepthMax + 1e-12; d += kDepthStep) {
      const std::vector<HandPart> parts = parts_at(d);
      const double gh = lowest_clear_height(parts, d);
      const double r = least_reserve(d, p_.depth_spread, gh);
      if (r < 0.0) continue;
      const double c = clearance_at(parts, d, gh).clearance;
      if (best.offer(c >= p_.clearance - 1e-9, r, c)) {
        depth = d;
        grasp_height_ = gh;
      }
    }
    for (int f : form_.fingers)
      chosen_[static_cast<std::size_t>(f)] = &nearest(f, depth);
    return depth;
  }

  // side: every finger must meet the cross-section at the same depth from the palm; of the
  // depths every finger serves, those where the approach clears the widened object, and of them
  // the one where the fingers can follow their lines farthest; where none clears, the one that
  // clears it most
  double choose_side_depth() {
    std::vector<double> common;
    for (const Option& o : options(thumb_)) {
      bool everyone = o.depth >= min_depth_ - 1e-12;
      for (int f : form_.fingers) {
        const auto& of = options(f);
        everyone = everyone && std::any_of(of.begin(), of.end(), [&](const Option& x) {
                     return std::abs(x.depth - o.depth) < 1e-9;
                   });
      }
      if (everyone) common.push_back(o.depth);
    }
    if (common.empty())
      fail(
          fmt::format("object radius: {:.1f} mm cannot be grasped from the side with form {}: no "
                      "depth from the palm (at least {:.1f} mm) is reachable by every finger",
                      object_.radius * 1e3, form_id_, min_depth_ * 1e3));
    double depth = common.front();
    DepthChoice best;
    for (double d : common) {
      const double c = clearance_at(parts_at(d), d, grasp_height_).clearance;
      if (best.offer(c >= p_.clearance - 1e-9, least_reserve(d, 0.0, grasp_height_), c)) depth = d;
    }
    for (int f : form_.fingers) {
      const auto& o = options(f);
      chosen_[static_cast<std::size_t>(f)] = &*std::find_if(
          o.begin(), o.end(), [&](const Option& x) { return std::abs(x.depth - depth) < 1e-9; });
    }
    return depth;
  }

  void check_depth_spread() const {
    const double depth = plan_.grasp_depth;
    for (int f : form_.fingers) {
      if (std::abs(chosen_[static_cast<std::size_t>(f)]->depth - depth) > p_.depth_spread + 1e-9)
        fail(fmt::format(
            "object grasp_height: finger {} reaches the object only from {:.1f} to {:.1f} mm "
            "below the palm, and no depth within {:.1f} mm of that serves every finger of form "
            "{} with the palm clear of the object's top ({:.1f} mm): grasp it elsewhere",
            finger(f).name, options(f).front().depth * 1e3, options(f).back().depth * 1e3,
            p_.depth_spread * 1e3, form_id_, object_.height * 1e3));
    }
  }

  // the chosen lines of the form's fingers, the parked posture of the others, the rest lengths
  void fill_fingers() {
    for (int f = 0; f < plan_.finger_count; ++f) {
      FingerPlan& p = plan_.fingers[static_cast<std::size_t>(f)];
      p.in_form = std::find(form_.fingers.begin(), form_.fingers.end(), f) != form_.fingers.end();
      if (p.in_form) {
        const Option& o = *chosen_[static_cast<std::size_t>(f)];
        p.q_open = o.q_open;
        p.q_grasp = o.q_grasp;
        p.open_point = fingertip_position(finger(f), p.q_open);
        p.grasp_point = o.grasp;
        p.trajectory_length = (p.grasp_point - p.open_point).norm();
        p.closing_direction = (p.grasp_point - p.open_point).normalized();
      } else {
        park(finger(f), p);
      }
    }
    for (int k = 1; k < plan_.form_size; ++k) {
      const int f = form_.fingers[static_cast<std::size_t>(k)];
      plan_.rest_lengths[static_cast<std::size_t>(k - 1)] =
          (plan_.fingers[static_cast<std::size_t>(thumb_)].grasp_point -
           plan_.fingers[static_cast<std::size_t>(f)].grasp_point)
              .norm();
    }
  }

  // parked: straight, abducted to the side away from the form's fingers
  Eigen::Vector3d parked_posture(const FingerModel& fin) const {
    const Eigen::Vector3d lo(fin.joints[0].lower, 0.0, 0.0);
    const Eigen::Vector3d hi(fin.joints[0].upper, 0.0, 0.0);
    const double y_lo = fingertip_position(fin, lo).y();
    const double y_hi = fingertip_position(fin, hi).y();
    return std::abs(y_lo - y_c_) > std::abs(y_hi - y_c_) ? lo : hi;
  }

  void park(const FingerModel& fin, FingerPlan& p) const {
    p.q_open = parked_posture(fin);
    p.q_grasp = p.q_open;
    p.open_point = fingertip_position(fin, p.q_open);
    p.grasp_point = p.open_point;
  }

  // the palm's pose in the object frame (origin at the base centre, z up, x the closing axis)
  void place_palm() {
    plan_.palm_p_object = Eigen::Vector3d(x_c_, y_c_, plan_.grasp_depth);
    plan_.object_T_palm = palm_pose(plan_.grasp_depth, grasp_height_);
  }

  // how the approach of the plan clears the widened object, and the offsets within the planned
  // error at which a part but the pads strikes the object itself on the way
  void measure_exposure() {
    const std::vector<HandPart> parts =
        moved(hand_parts(model_, plan_.open_posture()), plan_.object_T_palm);
    const WidenedObject w = widened();
    DescentClearance& d = plan_.descent;
    const Clearance c = least_clearance(parts, w, approach_);
    d.error = w.error;
    d.clearance = c.clearance;
    d.finger = c.finger;
    d.link = c.link;
    d.clear = c.clearance >= p_.clearance - 1e-9;
    WidenedObject placed = w;
    placed.error.setZero();
    const int nx = static_cast<int>(std::floor(w.error.x() / kExposureStep + 1e-9));
    const int ny = static_cast<int>(std::floor(w.error.y() / kExposureStep + 1e-9));
    for (int i = -nx; i <= nx; ++i) {
      for (int j = -ny; j <= ny; ++j) {
        const Eigen::Vector3d offset(i * kExposureStep, j * kExposureStep, 0.0);
        ++d.cells;
        if (least_clearance(moved(parts, Eigen::Isometry3d(Eigen::Translation3d(-offset))), placed,
                            approach_)
                .clearance >= 0.0)
          continue;
        d.exposed_min = d.exposed_cells == 0 ? offset.head<2>().eval()
                                             : d.exposed_min.cwiseMin(offset.head<2>()).eval();
        d.exposed_max = d.exposed_cells == 0 ? offset.head<2>().eval()
                                             : d.exposed_max.cwiseMax(offset.head<2>()).eval();
        ++d.exposed_cells;
      }
    }
  }

  // nothing of the hand may start below the table, and on a side grasp every finger of the form
  // must meet the object between its base and its top
  void check_clearances() const {
    for (int f : form_.fingers) {
      const FingerPlan& p = plan_.fingers[static_cast<std::size_t>(f)];
      const double tip_r = finger(f).tip_radius;
      for (const Eigen::Vector3d& pt : {p.open_point, p.grasp_point}) {
        const double z = plan_.to_object(pt).z();
        if (z - tip_r < p_.clearance)
          fail(fmt::format("object grasp_height: {:.1f} mm puts finger {} into the table",
                           grasp_height_ * 1e3, finger(f).name));
        if (approach_ == Approach::kSide && z > object_.height)
          fail(
              fmt::format("object grasp_height: {:.1f} mm puts finger {} above the object's top "
                          "({:.1f} mm)",
                          grasp_height_ * 1e3, finger(f).name, object_.height * 1e3));
      }
    }
    const Eigen::Vector3d half = 0.5 * model_.palm().size;
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Eigen::Vector3d corner(sx * half.x(), sy * half.y(), 0.0);
        if (plan_.to_object(corner).z() < p_.clearance)
          fail(fmt::format("object grasp_height: {:.1f} mm puts the palm into the table",
                           grasp_height_ * 1e3));
      }
    }
  }

  void fill_top_view() {
    for (int f = 0; f < plan_.finger_count; ++f) {
      const FingerPlan& p = plan_.fingers[static_cast<std::size_t>(f)];
      TopViewFinger& v = plan_.top_view[static_cast<std::size_t>(f)];
      v.in_form = p.in_form;
      v.footprint = plan_.to_object(p.open_point).head<2>();
      v.footprint_radius = finger(f).tip_radius;
      v.arrow_from = v.footprint;
      v.arrow_to = plan_.to_object(p.grasp_point).head<2>();
      const FingerFrames frames = finger_frames(finger(f), p.q_open);
      for (int l = 0; l < kLinksPerFinger; ++l) {
        const auto ls = static_cast<std::size_t>(l);
        v.chain[ls] = plan_.to_object(frames.link[ls].translation()).head<2>();
        v.link_radius[ls] = finger(f).links[ls].radius;
      }
      v.chain.back() = v.footprint;
    }
  }

  const HandModel& model_;
  int form_id_;
  Approach approach_;
  const ExpectedObject& object_;
  const PlanParams& p_;
  const FingerForm& form_;
  int thumb_;
  double grasp_height_;  // of the plan: the object's, or from the top the clearance rule's [m]
  GraspPlan plan_;
  double x_c_ = 0.0;  // the object's expected centre in the palm frame [m]
  double y_c_ = 0.0;
  std::vector<int> others_;                    // the non-thumb fingers by base y
  std::array<double, kMaxFingers> lateral_{};  // palm y of each finger's trajectory [m]
  double min_depth_ = 0.0;                     // the palm's least depth below its clearance [m]
  std::array<std::vector<Option>, kMaxFingers> options_;
  std::array<const Option*, kMaxFingers> chosen_{};
};

}  // namespace

GraspPlan plan_grasp(const HandModel& model, int form_id, Approach approach,
                     const ExpectedObject& object, const PlanParams& params) {
  return Planner(model, form_id, approach, object, params).run();
}

}  // namespace graspctl
