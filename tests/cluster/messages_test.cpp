// The messages between the ranks of an MPI campaign: every field survives the trip bit for bit
// (examples and seeded random specs and results), the documented layout is the one written, and
// a message that is short, of another layout or out of range is refused, naming the field.
#include "cluster/messages.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "tests/controller/property.hpp"
#include "tests/support/trial_compare.hpp"

namespace graspctl::cluster {
namespace {

using graspctl::test::same_double;
using graspctl::test::same_result;

TrialSpec example_spec() {
  TrialSpec s;
  s.object = "spray_bottle";
  s.form = 5;
  s.approach = Approach::kSide;
  s.strategy = Strategy::kNonAdaptive;
  s.offset_x = -0.015;
  s.offset_y = 0.0075;
  s.seed = 0x7FFF'FFFF'FFFF'FFFFULL;
  s.params = {{"grasp_stiffness", 110.0}, {"controller.closing_speed", 0.05}};
  s.disturbance.kind = DisturbanceKind::kBump;
  s.disturbance.magnitude = 4.5;
  s.disturbance.duration = 0.03;
  s.disturbance.move_threshold = 0.004;
  s.disturbance.recover_time = 0.75;
  s.engine = Engine::kMujoco;
  return s;
}

TrialResult example_result() {
  TrialResult r;
  r.outcome = Outcome::kFailure;
  r.failure_reason = "slid_out";
  r.metrics.approach_displacement = 0.0123;
  r.metrics.approach_tilt = -0.0;  // -0 must stay -0
  r.metrics.first_contact_finger = 3;
  r.metrics.first_contact_time = 0.731;
  r.metrics.contact_time = {0.8, kNotSeen, 0.731, kNotSeen, 1.25};
  r.metrics.grasp_force = {3.94, kNotSeen, 3.93, kNotSeen, 0.0};
  r.metrics.lift_height = 0.002;
  r.metrics.hold_slip = std::numeric_limits<double>::infinity();
  r.metrics.grasp_tilt = kNotSeen;
  r.metrics.final_tilt = 1.2;
  r.metrics.lift_rotation = 0.3;
  r.metrics.simulated_time = 4.5;
  r.metrics.solver_messages = 17;
  r.metrics.ended_when_decided = true;
  r.metrics.grasp_epsilon = 0.0421;
  r.metrics.grasp_volume = 3.5e-7;
  r.metrics.grasp_contacts = 4;
  r.metrics.pull_held_force = {3.9, 1.25, kNotSeen, 0.0, 3.9, 2.0};
  r.metrics.pull_moved = {0, 1, -1, 1, 0, 1};
  r.metrics.bump_recovered = 1;
  r.timing = {0.21, 0.01, 0.25};
  r.judged_by = "ana";
  r.note = "it turned in the hand";
  r.manual_disturbance = 0;
  return r;
}

void expect_same_spec(const TrialSpec& a, const TrialSpec& b) {
  EXPECT_EQ(a.object, b.object);
  EXPECT_EQ(a.form, b.form);
  EXPECT_EQ(a.approach, b.approach);
  EXPECT_EQ(a.strategy, b.strategy);
  EXPECT_TRUE(same_double(a.offset_x, b.offset_x));
  EXPECT_TRUE(same_double(a.offset_y, b.offset_y));
  EXPECT_EQ(a.seed, b.seed);
  ASSERT_EQ(a.params.size(), b.params.size());
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    EXPECT_EQ(a.params[i].first, b.params[i].first);
    EXPECT_TRUE(same_double(a.params[i].second, b.params[i].second)) << a.params[i].first;
  }
  EXPECT_EQ(a.disturbance.kind, b.disturbance.kind);
  EXPECT_TRUE(same_double(a.disturbance.magnitude, b.disturbance.magnitude));
  EXPECT_TRUE(same_double(a.disturbance.duration, b.disturbance.duration));
  EXPECT_TRUE(same_double(a.disturbance.move_threshold, b.disturbance.move_threshold));
  EXPECT_TRUE(same_double(a.disturbance.recover_time, b.disturbance.recover_time));
  EXPECT_EQ(a.engine, b.engine);
}

// what same_result leaves out: the quality, the disturbance, the timing, the verdict and the note
void expect_same_rest(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.metrics.ended_when_decided, b.metrics.ended_when_decided);
  EXPECT_TRUE(same_double(a.metrics.grasp_epsilon, b.metrics.grasp_epsilon));
  EXPECT_TRUE(same_double(a.metrics.grasp_volume, b.metrics.grasp_volume));
  EXPECT_EQ(a.metrics.grasp_contacts, b.metrics.grasp_contacts);
  for (std::size_t k = 0; k < a.metrics.pull_held_force.size(); ++k) {
    EXPECT_TRUE(same_double(a.metrics.pull_held_force[k], b.metrics.pull_held_force[k])) << k;
    EXPECT_EQ(a.metrics.pull_moved[k], b.metrics.pull_moved[k]) << k;
  }
  EXPECT_EQ(a.metrics.bump_recovered, b.metrics.bump_recovered);
  EXPECT_EQ(a.manual_disturbance, b.manual_disturbance);
  EXPECT_TRUE(same_double(a.timing.physics, b.timing.physics));
  EXPECT_TRUE(same_double(a.timing.controller, b.timing.controller));
  EXPECT_TRUE(same_double(a.timing.total, b.timing.total));
  EXPECT_EQ(a.judged_by, b.judged_by);
  EXPECT_EQ(a.note, b.note);
}

TEST(ClusterMessages, ATrialComesBackAsItWasSent) {
  const Message m = decode(encode_trial(42, example_spec()));
  EXPECT_EQ(m.kind, MessageKind::kTrial);
  EXPECT_EQ(m.sequence, 42U);
  expect_same_spec(std::get<TrialSpec>(m.body), example_spec());
}

TEST(ClusterMessages, AResultComesBackBitForBitWithNanAndNegativeZero) {
  const Message m = decode(encode_result(7, example_result()));
  EXPECT_EQ(m.kind, MessageKind::kResult);
  EXPECT_EQ(m.sequence, 7U);
  const auto& r = std::get<TrialResult>(m.body);
  std::string why;
  EXPECT_TRUE(same_result(r, example_result(), why)) << why;
  expect_same_rest(r, example_result());
  EXPECT_TRUE(std::signbit(r.metrics.approach_tilt));
}

TEST(ClusterMessages, HelloErrorAndControlMessagesComeBack) {
  const Message h = decode(encode_hello({3, 4711, 0xFEDCBA9876543210ULL, 16, "node-7"}));
  EXPECT_EQ(std::get<Hello>(h.body), (Hello{3, 4711, 0xFEDCBA9876543210ULL, 16, "node-7"}));
  const Message e = decode(encode_trial_error(9, {true, "no object called 'x'"}));
  EXPECT_EQ(e.sequence, 9U);
  EXPECT_EQ(std::get<TrialError>(e.body), (TrialError{true, "no object called 'x'"}));
  for (MessageKind k :
       {MessageKind::kStart, MessageKind::kAbort, MessageKind::kStop, MessageKind::kBye}) {
    const Message c = decode(encode_control(k));
    EXPECT_EQ(c.kind, k);
    EXPECT_TRUE(std::holds_alternative<std::monostate>(c.body));
  }
}

// the layout of docs/cluster.md, byte for byte
TEST(ClusterMessages, TheHeaderAndATrialBodyAreLaidOutAsDocumented) {
  TrialSpec s;
  s.object = "ab";
  s.form = 3;
  s.approach = Approach::kSide;
  s.strategy = Strategy::kAdaptive;
  s.offset_x = 1.0;
  s.offset_y = -2.0;
  s.seed = 0x0102030405060708ULL;
  s.params = {{"k", 0.5}};
  s.disturbance.kind = DisturbanceKind::kPull6;
  s.engine = Engine::kMujoco;
  const std::vector<std::byte> b = encode_trial(0x1122334455667788ULL, s);
  const auto at = [&](std::size_t i) { return std::to_integer<unsigned>(b.at(i)); };
  ASSERT_EQ(b.size(), kHeaderBytes + (4 + 2) + 4 + 1 + 1 + 8 + 8 + 8 + 4 + (4 + 1) + 8 + 1 + 8 + 8 +
                          8 + 8 + 1);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()), 4), "GCTM");
  EXPECT_EQ(at(4) | (at(5) << 8), kMessageLayout);
  EXPECT_EQ(at(6), 3U);  // kind: trial
  EXPECT_EQ(at(7), 0U);
  EXPECT_EQ(at(8), 0x88U);   // sequence, little-endian
  EXPECT_EQ(at(15), 0x11U);  //
  EXPECT_EQ(at(16), 2U);     // object: length 2, then "ab"
  EXPECT_EQ(at(20), static_cast<unsigned>('a'));
  EXPECT_EQ(at(22), 3U);  // form
  EXPECT_EQ(at(26), 1U);  // approach: side
  EXPECT_EQ(at(27), 0U);  // strategy: adaptive
  std::uint64_t x = 0;
  for (int i = 0; i < 8; ++i)
    x |= static_cast<std::uint64_t>(at(28 + static_cast<std::size_t>(i))) << (8 * i);
  EXPECT_EQ(std::bit_cast<double>(x), 1.0);  // offset_x as IEEE-754 bits
  EXPECT_EQ(at(44), 0x08U);                  // seed, little-endian
  EXPECT_EQ(at(52), 1U);                     // one parameter
  EXPECT_EQ(at(69), 1U);                     // disturbance kind: pull6, after the parameter
  EXPECT_EQ(at(102), 1U);                    // engine: mujoco, the last byte
}

// seeded random specs and results, the count raised by GRASPCTL_PROPERTY_SCALE
TEST(ClusterMessages, RandomSpecsAndResultsSurviveTheTrip) {
  std::mt19937_64 rng(20261217);
  const auto bits = [&] { return std::bit_cast<double>(rng()); };  // any double, NaNs included
  const auto text = [&](std::size_t max) {
    std::string s(std::uniform_int_distribution<std::size_t>(0, max)(rng), '\0');
    for (char& c : s)
      c = static_cast<char>(rng());  // any byte, NUL included
    return s;
  };
  const int cases = graspctl::testing::property_cases(2000);
  for (int i = 0; i < cases; ++i) {
    TrialSpec s;
    s.object = text(40);
    s.form = static_cast<int>(rng());
    s.approach = static_cast<Approach>(rng() % 2);
    s.strategy = static_cast<Strategy>(rng() % 2);
    s.offset_x = bits();
    s.offset_y = bits();
    s.seed = rng();
    for (std::size_t n = rng() % 6; n > 0; --n)
      s.params.emplace_back(text(30), bits());
    s.disturbance.kind = static_cast<DisturbanceKind>(rng() % 3);
    for (double* d : {&s.disturbance.magnitude, &s.disturbance.duration,
                      &s.disturbance.move_threshold, &s.disturbance.recover_time})
      *d = bits();
    s.engine = static_cast<Engine>(rng() % 2);
    const std::uint64_t seq = rng();
    const Message ms = decode(encode_trial(seq, s));
    ASSERT_EQ(ms.sequence, seq);
    expect_same_spec(std::get<TrialSpec>(ms.body), s);

    TrialResult r;
    r.outcome = static_cast<Outcome>(rng() % 3);
    r.failure_reason = text(64);
    TrialMetrics& m = r.metrics;
    for (double* d : {&m.approach_displacement, &m.approach_tilt, &m.first_contact_time,
                      &m.lift_height, &m.hold_slip, &m.grasp_tilt, &m.final_tilt, &m.lift_rotation,
                      &m.simulated_time, &r.timing.physics, &r.timing.controller, &r.timing.total})
      *d = bits();
    for (std::size_t f = 0; f < kMaxFingers; ++f) {
      m.contact_time[f] = bits();
      m.grasp_force[f] = bits();
    }
    m.first_contact_finger = static_cast<int>(rng());
    m.solver_messages = static_cast<int>(rng());
    m.ended_when_decided = rng() % 2 == 1;
    m.grasp_epsilon = bits();
    m.grasp_volume = bits();
    m.grasp_contacts = static_cast<int>(rng());
    for (std::size_t k = 0; k < m.pull_held_force.size(); ++k) {
      m.pull_held_force[k] = bits();
      m.pull_moved[k] = static_cast<int>(rng());
    }
    m.bump_recovered = static_cast<int>(rng());
    r.manual_disturbance = static_cast<int>(rng());
    r.judged_by = text(64);
    r.note = text(200);
    const Message mr = decode(encode_result(seq, r));
    const auto& back = std::get<TrialResult>(mr.body);
    std::string why;
    ASSERT_TRUE(same_result(back, r, why)) << "case " << i << ": " << why;
    ASSERT_EQ(back.outcome, r.outcome);
    expect_same_rest(back, r);
    if (::testing::Test::HasFailure()) FAIL() << "case " << i;
  }
}

// decoding these throws MessageError whose text holds expected
void expect_refused(const std::vector<std::byte>& bytes, const std::string& expected) {
  try {
    decode(bytes);
    ADD_FAILURE() << "decoded a message that should be refused (" << expected << ")";
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(ClusterMessages, EveryShortenedMessageIsRefused) {
  for (const std::vector<std::byte>& whole :
       {encode_trial(1, example_spec()), encode_result(2, example_result()),
        encode_hello({1, 2, 3, 4, "h"}), encode_trial_error(3, {false, "x"}),
        encode_control(MessageKind::kStop)}) {
    for (std::size_t n = 0; n < whole.size(); ++n)
      expect_refused({whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n)},
                     "message too short");
  }
}

TEST(ClusterMessages, ForeignOrMalformedMessagesAreRefusedNamingTheField) {
  const std::vector<std::byte> trial = encode_trial(1, example_spec());
  const auto with = [&](std::vector<std::byte> b, std::size_t i, unsigned v) {
    b.at(i) = static_cast<std::byte>(v);
    return b;
  };
  expect_refused(with(trial, 0, 'X'), "not a graspctl cluster message");
  expect_refused(with(trial, 4, kMessageLayout + 1), "layout version 4");
  expect_refused(with(trial, 6, 0), "unknown kind 0");
  expect_refused(with(trial, 6, 9), "unknown kind 9");
  expect_refused(with(trial, 7, 1), "reserved byte");
  // the object's length beyond what is left
  expect_refused(with(trial, 19, 0x7F), "field object");
  const std::size_t approach = kHeaderBytes + 4 + example_spec().object.size() + 4;
  expect_refused(with(trial, approach, 2), "field approach");
  expect_refused(with(trial, approach + 1, 7), "field strategy");
  std::vector<std::byte> longer = trial;
  longer.push_back(std::byte{0});
  expect_refused(longer, "1 byte left after its last field");
  // the disturbance kind: the byte after the last parameter, 34 bytes from the end
  expect_refused(with(trial, trial.size() - 34, 3), "field disturbance kind");
  // the engine: the last byte
  expect_refused(with(trial, trial.size() - 1, 2), "field engine");

  const std::vector<std::byte> result = encode_result(2, example_result());
  expect_refused(with(result, kHeaderBytes, 3), "field outcome");
  // the finger count in front of contact_time
  const std::size_t fingers =
      kHeaderBytes + 1 + 4 + example_result().failure_reason.size() + 8 + 8 + 4 + 8;
  expect_refused(with(result, fingers, 4), "4 fingers, expected 5");
  const std::vector<std::byte> error = encode_trial_error(3, {false, "x"});
  expect_refused(with(error, kHeaderBytes, 2), "field config");
}

}  // namespace
}  // namespace graspctl::cluster
