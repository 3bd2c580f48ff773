#include "cluster/messages.hpp"

#include <fmt/format.h>

#include <array>

namespace graspctl::cluster {
namespace {

constexpr std::array<std::uint8_t, 4> kMagic{'G', 'C', 'T', 'M'};

// writes the fields of a result's metrics and timing, in the layout's order
struct FieldWriter {
  WireWriter& w;
  void f64(double v, const char*) { w.f64(v); }
  void i32(int v, const char*) { w.i32(v); }
  void flag(bool v, const char*) { w.u8(v ? 1 : 0); }
  void fingers(const std::array<double, kMaxFingers>& v, const char*) {
    w.u8(static_cast<std::uint8_t>(kMaxFingers));
    for (double x : v)
      w.f64(x);
  }
  void pulls(const std::array<double, 6>& force, const std::array<int, 6>& moved, const char*) {
    for (std::size_t k = 0; k < force.size(); ++k) {
      w.f64(force[k]);
      w.i32(moved[k]);
    }
  }
};

// reads them back in the same order
struct FieldReader {
  WireReader& r;
  void f64(double& v, const char* name) { v = r.f64(name); }
  void i32(int& v, const char* name) { v = r.i32(name); }
  void flag(bool& v, const char* name) { v = r.flag(name); }
  void fingers(std::array<double, kMaxFingers>& v, const char* name) {
    const std::size_t at = r.offset();
    const std::uint8_t n = r.u8(name);
    if (n != kMaxFingers)
      throw MessageError(fmt::format("message field {} at byte {}: {} fingers, expected {}", name,
                                     at, n, kMaxFingers));
    for (double& x : v)
      x = r.f64(name);
  }
  void pulls(std::array<double, 6>& force, std::array<int, 6>& moved, const char* name) {
    for (std::size_t k = 0; k < force.size(); ++k) {
      force[k] = r.f64(name);
      moved[k] = r.i32(name);
    }
  }
};

// one list of a result's numeric fields serves both directions, so that they cannot drift apart
template <class Metrics, class Timing, class Fields>
void result_numbers(Metrics& m, Timing& t, Fields&& f) {
  f.f64(m.approach_displacement, "approach_displacement");
  f.f64(m.approach_tilt, "approach_tilt");
  f.i32(m.first_contact_finger, "first_contact_finger");
  f.f64(m.first_contact_time, "first_contact_time");
  f.fingers(m.contact_time, "contact_time");
  f.fingers(m.grasp_force, "grasp_force");
  f.f64(m.lift_height, "lift_height");
  f.f64(m.hold_slip, "hold_slip");
  f.f64(m.grasp_tilt, "grasp_tilt");
  f.f64(m.final_tilt, "final_tilt");
  f.f64(m.lift_rotation, "lift_rotation");
  f.f64(m.simulated_time, "simulated_time");
  f.i32(m.solver_messages, "solver_messages");
  f.flag(m.ended_when_decided, "ended_when_decided");
  f.f64(m.grasp_epsilon, "grasp_epsilon");
  f.f64(m.grasp_volume, "grasp_volume");
  f.i32(m.grasp_contacts, "grasp_contacts");
  f.pulls(m.pull_held_force, m.pull_moved, "pulls");
  f.i32(m.bump_recovered, "bump_recovered");
  f.f64(t.physics, "timing.physics");
  f.f64(t.controller, "timing.controller");
  f.f64(t.total, "timing.total");
}

WireWriter header(MessageKind kind, std::uint64_t sequence) {
  WireWriter w;
  for (std::uint8_t b : kMagic)
    w.u8(b);
  w.u16(kMessageLayout);
  w.u8(static_cast<std::uint8_t>(kind));
  w.u8(0);
  w.u64(sequence);
  return w;
}

// an enumeration's byte, refused beyond its last value
std::uint8_t enum_byte(WireReader& r, const char* field, std::uint8_t last) {
  const std::size_t at = r.offset();
  const std::uint8_t v = r.u8(field);
  if (v > last)
    throw MessageError(
        fmt::format("message field {} at byte {}: expected 0 to {}, found {}", field, at, last, v));
  return v;
}

MessageKind read_header(WireReader& r, std::uint64_t& sequence) {
  for (std::uint8_t expected : kMagic)
    if (r.u8("magic") != expected)
      throw MessageError("not a graspctl cluster message: the first 4 bytes are not \"GCTM\"");
  const std::uint16_t layout = r.u16("layout version");
  if (layout != kMessageLayout)
    throw MessageError(fmt::format(
        "message of layout version {}, this graspctl-mpi reads version {}: run the same graspctl "
        "build on every rank",
        layout, kMessageLayout));
  const std::uint8_t kind = r.u8("kind");
  if (kind < static_cast<std::uint8_t>(MessageKind::kHello) ||
      kind > static_cast<std::uint8_t>(MessageKind::kBye))
    throw MessageError(fmt::format("message of unknown kind {} (expected 1 to 8)", kind));
  if (r.u8("reserved") != 0) throw MessageError("message header: the reserved byte 7 is not 0");
  sequence = r.u64("sequence");
  return static_cast<MessageKind>(kind);
}

TrialSpec read_spec(WireReader& r) {
  TrialSpec s;
  s.object = r.text("object");
  s.form = r.i32("form");
  s.approach = static_cast<Approach>(enum_byte(r, "approach", 1));
  s.strategy = static_cast<Strategy>(enum_byte(r, "strategy", 1));
  s.offset_x = r.f64("offset_x");
  s.offset_y = r.f64("offset_y");
  s.seed = r.u64("seed");
  const std::size_t at = r.offset();
  const std::uint32_t n = r.u32("parameter count");
  if (n > kMaxTrialParams)
    throw MessageError(fmt::format("message field parameter count at byte {}: {}, at most {}", at,
                                   n, kMaxTrialParams));
  s.params.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::string name = r.text("parameter name");
    s.params.emplace_back(std::move(name), r.f64("parameter value"));
  }
  s.disturbance.kind = static_cast<DisturbanceKind>(enum_byte(r, "disturbance kind", 2));
  s.disturbance.magnitude = r.f64("disturbance magnitude");
  s.disturbance.duration = r.f64("disturbance duration");
  s.disturbance.move_threshold = r.f64("disturbance move_threshold");
  s.disturbance.recover_time = r.f64("disturbance recover_time");
  s.engine = static_cast<Engine>(enum_byte(r, "engine", 1));
  return s;
}

TrialResult read_result(WireReader& r) {
  TrialResult t;
  t.outcome = static_cast<Outcome>(enum_byte(r, "outcome", 2));
  t.failure_reason = r.text("failure_reason");
  result_numbers(t.metrics, t.timing, FieldReader{r});
  t.judged_by = r.text("judged_by");
  t.note = r.text("note");
  t.manual_disturbance = r.i32("manual_disturbance");
  return t;
}

}  // namespace

const char* to_string(MessageKind kind) noexcept {
  switch (kind) {
    case MessageKind::kHello:
      return "hello";
    case MessageKind::kStart:
      return "start";
    case MessageKind::kTrial:
      return "trial";
    case MessageKind::kResult:
      return "result";
    case MessageKind::kTrialError:
      return "trial error";
    case MessageKind::kAbort:
      return "abort";
    case MessageKind::kStop:
      return "stop";
    case MessageKind::kBye:
      return "bye";
  }
  return "?";
}

std::vector<std::byte> encode_hello(const Hello& hello) {
  WireWriter w = header(MessageKind::kHello, 0);
  w.i32(hello.jobs);
  w.i64(hello.pid);
  w.u64(hello.data);
  w.i32(hello.cores);
  w.text(hello.host, "host");
  return w.take();
}

std::vector<std::byte> encode_trial(std::uint64_t sequence, const TrialSpec& spec) {
  WireWriter w = header(MessageKind::kTrial, sequence);
  w.text(spec.object, "object");
  w.i32(spec.form);
  w.u8(static_cast<std::uint8_t>(spec.approach));
  w.u8(static_cast<std::uint8_t>(spec.strategy));
  w.f64(spec.offset_x);
  w.f64(spec.offset_y);
  w.u64(spec.seed);
  if (spec.params.size() > kMaxTrialParams)
    throw MessageError(fmt::format("trial message: {} parameters, at most {}", spec.params.size(),
                                   kMaxTrialParams));
  w.u32(static_cast<std::uint32_t>(spec.params.size()));
  for (const auto& [name, value] : spec.params) {
    w.text(name, "parameter name");
    w.f64(value);
  }
  w.u8(static_cast<std::uint8_t>(spec.disturbance.kind));
  w.f64(spec.disturbance.magnitude);
  w.f64(spec.disturbance.duration);
  w.f64(spec.disturbance.move_threshold);
  w.f64(spec.disturbance.recover_time);
  w.u8(static_cast<std::uint8_t>(spec.engine));
  return w.take();
}

std::vector<std::byte> encode_result(std::uint64_t sequence, const TrialResult& result) {
  WireWriter w = header(MessageKind::kResult, sequence);
  w.u8(static_cast<std::uint8_t>(result.outcome));
  w.text(result.failure_reason, "failure_reason");
  result_numbers(result.metrics, result.timing, FieldWriter{w});
  w.text(result.judged_by, "judged_by");
  w.text(result.note, "note");
  w.i32(result.manual_disturbance);
  return w.take();
}

std::vector<std::byte> encode_trial_error(std::uint64_t sequence, const TrialError& error) {
  WireWriter w = header(MessageKind::kTrialError, sequence);
  w.u8(error.config ? 1 : 0);
  w.text(error.what, "what");
  return w.take();
}

std::vector<std::byte> encode_control(MessageKind kind) {
  return header(kind, 0).take();
}

Message decode(std::span<const std::byte> bytes) {
  WireReader r(bytes);
  Message m;
  m.kind = read_header(r, m.sequence);
  switch (m.kind) {
    case MessageKind::kHello: {
      Hello h;
      h.jobs = r.i32("jobs");
      h.pid = r.i64("pid");
      h.data = r.u64("data");
      h.cores = r.i32("cores");
      h.host = r.text("host");
      if (h.jobs < 0)
        throw MessageError(fmt::format("hello message: jobs {}, expected 0 or more", h.jobs));
      m.body = std::move(h);
      break;
    }
    case MessageKind::kTrial:
      m.body = read_spec(r);
      break;
    case MessageKind::kResult:
      m.body = read_result(r);
      break;
    case MessageKind::kTrialError: {
      TrialError e;
      e.config = r.flag("config");
      e.what = r.text("what");
      m.body = std::move(e);
      break;
    }
    case MessageKind::kStart:
    case MessageKind::kAbort:
    case MessageKind::kStop:
    case MessageKind::kBye:
      break;
  }
  r.expect_end(to_string(m.kind));
  return m;
}

}  // namespace graspctl::cluster
