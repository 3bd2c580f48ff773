#include "storage/trial_store.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "storage/schema.hpp"
#include "storage/text_limits.hpp"

namespace graspctl {
namespace {

// offsets are multiples of the grid step; compare them with a tolerance well below a micrometre
constexpr double kOffsetTolMm = 1e-6;

constexpr std::string_view kCampaignColumns =
    "id, name, revision, label, description, operator, backend, placement, grid_step_mm, plan, "
    "created_at";

CampaignInfo read_campaign(const Statement& s, int first = 0) {
  CampaignInfo c;
  c.id = s.column_int(first + 0);
  c.name = s.column_text(first + 1);
  c.revision = static_cast<int>(s.column_int(first + 2));
  c.label = s.column_text(first + 3);
  c.description = s.column_text(first + 4);
  c.operator_name = s.column_text(first + 5);
  c.backend = s.column_text(first + 6);
  c.placement = s.column_text(first + 7);
  if (!s.is_null(first + 8)) c.grid_step_mm = s.column_double(first + 8);
  c.plan = s.column_text(first + 9);
  c.created_at = s.column_text(first + 10);
  return c;
}

// no column of results has one of these names (nor one of kResultColumns a column of trials), so
// a join of the two tables names both lists unqualified
constexpr std::string_view kTrialColumns =
    "id, position, object, form, approach, strategy, offset_x_mm, offset_y_mm, repetition, seed, "
    "params, engine";
constexpr int kTrialColumnCount = 12;
static_assert(std::ranges::count(kTrialColumns, ',') + 1 == kTrialColumnCount);

PlannedTrial read_trial(const Statement& s, int first = 0) {
  PlannedTrial t;
  t.id = s.column_int(first + 0);
  t.position = static_cast<int>(s.column_int(first + 1));
  t.object = s.column_text(first + 2);
  t.form = static_cast<int>(s.column_int(first + 3));
  t.approach = s.column_text(first + 4);
  t.strategy = s.column_text(first + 5);
  t.offset_x_mm = s.column_double(first + 6);
  t.offset_y_mm = s.column_double(first + 7);
  t.repetition = static_cast<int>(s.column_int(first + 8));
  t.seed = s.column_int(first + 9);
  t.params = s.column_text(first + 10);
  t.engine = s.column_text(first + 11);  // NULL (a real hand): empty
  return t;
}

constexpr std::string_view kResultColumns =
    "outcome, failure_reason, wall_time_s, approach_displacement_mm, approach_tilt_deg, "
    "first_contact_finger, first_contact_time_s, contact_times_s, grasp_forces_n, lift_height_mm, "
    "hold_slip_mm, grasp_tilt_deg, final_tilt_deg, simulated_time_s, solver_messages, note, "
    "judged_by, grasp_epsilon, grasp_volume, grasp_contacts, disturbance, disturbance_passed, "
    "pull_plus_x_n, pull_minus_x_n, pull_plus_y_n, pull_minus_y_n, pull_plus_z_n, "
    "pull_minus_z_n, finished_at";
// the place of finished_at in kResultColumns (read_result reads the ones before it)
constexpr int kFinishedAtColumn = 28;
static_assert(std::ranges::count(kResultColumns.substr(0, kResultColumns.find("finished_at")),
                                 ',') == kFinishedAtColumn);

StoredResult read_result(const Statement& s, int first) {
  StoredResult r;
  r.outcome = s.column_text(first + 0);
  r.failure_reason = s.column_text(first + 1);
  r.wall_time_s = s.column_double(first + 2);
  r.approach_displacement_mm = s.column_double(first + 3);
  r.approach_tilt_deg = s.column_double(first + 4);
  if (auto f = s.column_optional_int(first + 5)) r.first_contact_finger = static_cast<int>(*f);
  r.first_contact_time_s = s.column_double(first + 6);
  r.contact_times_s = s.column_text(first + 7);
  r.grasp_forces_n = s.column_text(first + 8);
  r.lift_height_mm = s.column_double(first + 9);
  r.hold_slip_mm = s.column_double(first + 10);
  r.grasp_tilt_deg = s.column_double(first + 11);
  r.final_tilt_deg = s.column_double(first + 12);
  r.simulated_time_s = s.column_double(first + 13);
  r.solver_messages = static_cast<int>(s.column_int(first + 14));
  r.note = s.column_text(first + 15);
  r.judged_by = s.column_text(first + 16);
  r.grasp_epsilon = s.column_double(first + 17);
  r.grasp_volume = s.column_double(first + 18);
  if (auto n = s.column_optional_int(first + 19)) r.grasp_contacts = static_cast<int>(*n);
  r.disturbance = s.column_text(first + 20);
  if (auto passed = s.column_optional_int(first + 21)) r.disturbance_passed = *passed != 0;
  for (std::size_t k = 0; k < r.pull_held_n.size(); ++k)
    r.pull_held_n[k] = s.column_double(first + 22 + static_cast<int>(k));
  return r;
}

// a setting from the columns object, form and approach (0, 1, 2), params and the engine (their
// own columns; the engine read as coalesce(engine, ''), so that a real hand's trials, NULL, are
// one setting that equals GraspSetting::engine "")
GraspSetting read_setting(const Statement& s, int params_column, int engine_column) {
  return {s.column_text(0), static_cast<int>(s.column_int(1)), s.column_text(2),
          s.column_text(params_column), s.column_text(engine_column)};
}

void count(StrategyTally& t, std::string_view outcome, int n) {
  if (outcome == "success")
    t.successes += n;
  else if (outcome == "failure")
    t.failures += n;
  else if (outcome == "error")
    t.errors += n;
}

QueryResult collect(Statement& s) {
  QueryResult out;
  for (int i = 0; i < s.column_count(); ++i)
    out.columns.push_back(s.column_name(i));
  while (s.step()) {
    std::vector<SqlValue> row;
    row.reserve(out.columns.size());
    for (int i = 0; i < s.column_count(); ++i)
      row.push_back(s.column_value(i));
    out.rows.push_back(std::move(row));
  }
  return out;
}

// a filter's value as its column's type: a whole number, a number, one of a column's words or a
// text; anything else is refused, naming the filter and what the column holds
SqlValue filter_value(const ColumnFilter& f) {
  const std::string& text = f.value;
  const auto fail = [&](std::string_view expected) {
    throw StorageError(fmt::format("query: {}={}: {} holds {}; found '{}'", f.column, text,
                                   f.column, expected, text));
  };
  switch (schema::trial_results_column_type(f.column)) {
    case schema::ColumnType::kInteger: {
      std::int64_t i = 0;
      auto [p, e] = std::from_chars(text.data(), text.data() + text.size(), i);
      if (e != std::errc() || p != text.data() + text.size())
        fail(fmt::format("whole numbers (for example {}=2)", f.column));
      return i;
    }
    case schema::ColumnType::kReal: {
      double d = 0.0;
      auto [p, e] = std::from_chars(text.data(), text.data() + text.size(), d);
      if (e != std::errc() || p != text.data() + text.size() || !std::isfinite(d))
        fail(fmt::format("numbers (for example {}=10 or {}=-2.5)", f.column, f.column));
      return d;
    }
    case schema::ColumnType::kText:
      break;
  }
  // the swept values as the canonical JSON they are stored as: numbers match as numbers (110
  // finds 110.0), whatever the order of the names
  if (f.column == "params") {
    try {
      return encode_params(decode_params(text));
    } catch (const StorageError&) {
      fail("a JSON object of swept values (for example params='{\"object.friction\":0.3}')");
    }
  }
  const std::vector<std::string_view> words = schema::trial_results_column_values(f.column);
  if (!words.empty() && std::ranges::find(words, text) == words.end())
    fail(fmt::format("one of: {}", fmt::join(words, ", ")));
  return text;
}

// a trial's engine as its campaign's backend allows: none on a real hand, else one of the two
// (the column's CHECK refuses other names, but in SQLite's words and without the trial)
void check_engine(const Database& db, const CampaignInfo& info, const PlannedTrial& t) {
  const bool real_hand = info.backend.starts_with("can:");
  if (real_hand ? t.engine.empty() : t.engine == "ode" || t.engine == "mujoco") return;
  throw StorageError(fmt::format(
      "database {}: campaign '{}' (backend {}): the trial at position {} has engine '{}'; {}",
      db.path(), info.name, info.backend, t.position, t.engine,
      real_hand ? "a real hand's trials have none (an empty engine)"
                : "a simulated trial's is 'ode' or 'mujoco'"));
}

// the storage's own guard of a free text, behind the one at the edge that names the file or field
void check_text(const Database& db, const std::string& what, const TextLimit& limit,
                std::string_view text) {
  const std::string problem = text_problem(limit, text);
  if (!problem.empty())
    throw StorageError(
        fmt::format("database {}: {}: {}: {}", db.path(), what, limit.field, problem));
}

// the finished ODE trials a of a campaign (?1), each joined with its finished MuJoCo twin b: every
// planned column but the id, the position and the engine equal. The offsets are compared exactly:
// both trials come from the same point of the same plan
constexpr std::string_view kEnginePairsJoin =
    "FROM trials a JOIN results ra ON ra.trial_id = a.id JOIN trials b ON b.campaign_id = "
    "a.campaign_id AND b.engine = 'mujoco' AND b.object = a.object AND b.form = a.form AND "
    "b.approach = a.approach AND b.params = a.params AND b.strategy = a.strategy AND "
    "b.offset_x_mm = a.offset_x_mm AND b.offset_y_mm = a.offset_y_mm AND b.repetition = "
    "a.repetition AND b.seed = a.seed JOIN results rb ON rb.trial_id = b.id WHERE a.campaign_id "
    "= ?1 AND a.engine = 'ode'";

EnginePair read_engine_pair(const Statement& s) {
  EnginePair p;
  p.setting = read_setting(s, 3, 4);
  p.strategy = s.column_text(5);
  p.offset_x_mm = s.column_double(6);
  p.offset_y_mm = s.column_double(7);
  p.repetition = static_cast<int>(s.column_int(8));
  p.seed = s.column_int(9);
  p.ode_trial_id = s.column_int(10);
  p.mujoco_trial_id = s.column_int(11);
  p.ode_success = s.column_text(12) == "success";
  p.mujoco_success = s.column_text(13) == "success";
  p.ode_reason = s.column_text(14);
  p.mujoco_reason = s.column_text(15);
  return p;
}

}  // namespace

std::vector<std::string> trial_results_columns() {
  return {std::begin(schema::kTrialResultsColumns), std::end(schema::kTrialResultsColumns)};
}

std::optional<CampaignInfo> TrialStore::find_campaign(std::string_view name,
                                                      std::optional<int> revision) const {
  Statement s = db_.prepare(
      revision ? fmt::format("SELECT {} FROM campaigns WHERE name = ?1 AND revision = ?2",
                             kCampaignColumns)
               : fmt::format("SELECT {} FROM campaigns WHERE name = ?1 ORDER BY revision DESC "
                             "LIMIT 1",
                             kCampaignColumns));
  s.bind(1, name);
  if (revision) s.bind(2, *revision);
  if (!s.step()) return std::nullopt;
  return read_campaign(s);
}

CampaignInfo TrialStore::require_campaign(std::string_view name,
                                          std::optional<int> revision) const {
  if (auto c = find_campaign(name, revision)) return *c;
  std::string names;
  Statement s = db_.prepare("SELECT DISTINCT name FROM campaigns ORDER BY name");
  while (s.step())
    names += (names.empty() ? "" : ", ") + s.column_text(0);
  const std::string which =
      revision ? fmt::format("'{}' revision {}", name, *revision) : fmt::format("'{}'", name);
  throw StorageError(fmt::format("database {}: no campaign {} (campaigns stored: {})", db_.path(),
                                 which, names.empty() ? "none" : names));
}

CampaignInfo TrialStore::create_campaign(const CampaignInfo& info,
                                         const std::vector<PlannedTrial>& trials,
                                         const std::atomic<bool>* stop) {
  check_text(db_, "campaign " + info.name, kLabelLimit, info.label);
  check_text(db_, "campaign " + info.name, kDescriptionLimit, info.description);
  check_text(db_, "campaign " + info.name, kOperatorLimit, info.operator_name);
  for (const PlannedTrial& p : trials)
    check_engine(db_, info, p);
  Transaction tx(db_);
  if (find_campaign(info.name, info.revision))
    throw StorageError(fmt::format("database {}: campaign '{}' revision {} exists already",
                                   db_.path(), info.name, info.revision));
  Statement c = db_.prepare(
      "INSERT INTO campaigns (name, revision, label, description, operator, backend, placement, "
      "grid_step_mm, plan) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  c.bind(1, info.name).bind(2, info.revision).bind(3, info.label).bind(4, info.description);
  c.bind(5, info.operator_name).bind(6, info.backend).bind(7, info.placement);
  c.bind(8, info.grid_step_mm).bind(9, info.plan);
  c.run();
  const std::int64_t id = db_.scalar_int("SELECT last_insert_rowid()").value_or(0);
  Statement t = db_.prepare(
      "INSERT INTO trials (campaign_id, position, object, form, approach, strategy, offset_x_mm, "
      "offset_y_mm, repetition, seed, params, engine) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
      "?10, ?11, ?12)");
  // a signal is looked for every few thousand rows: a plan of a million trials takes seconds
  constexpr std::size_t kStopCheck = 4096;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const PlannedTrial& p = trials[i];
    if (stop != nullptr && i % kStopCheck == 0 && stop->load())
      throw StoppedError(
          fmt::format("campaign '{}': stopped while its plan of {} trials was "
                      "stored; nothing of it was stored",
                      info.name, trials.size()));
    t.bind(1, id).bind(2, p.position).bind(3, p.object).bind(4, p.form).bind(5, p.approach);
    t.bind(6, p.strategy).bind(7, p.offset_x_mm).bind(8, p.offset_y_mm).bind(9, p.repetition);
    t.bind(10, p.seed).bind(11, p.params).bind_text_or_null(12, p.engine);
    t.run();
  }
  tx.commit();
  return require_campaign(info.name, info.revision);
}

std::vector<CampaignProgress> TrialStore::list_campaigns() const {
  std::vector<CampaignProgress> out;
  Statement s = db_.prepare(
      fmt::format("SELECT {} FROM campaigns ORDER BY name, revision", kCampaignColumns));
  std::vector<std::int64_t> ids;
  while (s.step())
    ids.push_back(s.column_int(0));
  out.reserve(ids.size());
  for (std::int64_t id : ids)
    out.push_back(progress(id));
  return out;
}

std::vector<TrialPace> TrialStore::trial_paces() const {
  Statement s = db_.prepare(
      "SELECT t.form, coalesce(t.engine, ''), avg(r.wall_time_s), count(*) FROM trials t JOIN "
      "results r ON r.trial_id = t.id WHERE r.wall_time_s > 0 GROUP BY 1, 2 ORDER BY 1, 2");
  std::vector<TrialPace> out;
  while (s.step()) {
    out.push_back(TrialPace{static_cast<int>(s.column_int(0)), s.column_text(1), s.column_double(2),
                            static_cast<int>(s.column_int(3))});
  }
  return out;
}

CampaignProgress TrialStore::progress(std::int64_t campaign_id) const {
  CampaignProgress p;
  Statement c =
      db_.prepare(fmt::format("SELECT {} FROM campaigns WHERE id = ?1", kCampaignColumns));
  c.bind(1, campaign_id);
  if (!c.step())
    throw StorageError(fmt::format("database {}: no campaign with id {}", db_.path(), campaign_id));
  p.campaign = read_campaign(c);
  // one read transaction, so the counts belong together while a campaign writes
  Statement s = db_.prepare(
      "SELECT t.strategy, r.outcome, count(*) FROM trials t LEFT JOIN results r ON r.trial_id = "
      "t.id WHERE t.campaign_id = ?1 GROUP BY t.strategy, r.outcome");
  s.bind(1, campaign_id);
  StrategyTally adaptive{"adaptive"};
  StrategyTally non_adaptive{"non_adaptive"};
  while (s.step()) {
    StrategyTally& t = s.column_text(0) == "adaptive" ? adaptive : non_adaptive;
    const int n = static_cast<int>(s.column_int(2));
    t.planned += n;
    p.planned += n;
    if (!s.is_null(1)) {
      count(t, s.column_text(1), n);
      p.done += n;
    }
  }
  if (adaptive.planned > 0) p.strategies.push_back(adaptive);
  if (non_adaptive.planned > 0) p.strategies.push_back(non_adaptive);
  return p;
}

std::vector<PlannedTrial> TrialStore::planned_trials(std::int64_t campaign_id,
                                                     bool pending_only) const {
  Statement s = db_.prepare(fmt::format(
      "SELECT {} FROM trials t WHERE campaign_id = ?1 {} ORDER BY position", kTrialColumns,
      pending_only ? "AND NOT EXISTS (SELECT 1 FROM results r WHERE r.trial_id = t.id)" : ""));
  s.bind(1, campaign_id);
  std::vector<PlannedTrial> out;
  while (s.step())
    out.push_back(read_trial(s));
  return out;
}

bool TrialStore::store_result(std::int64_t trial_id, const StoredResult& r) {
  Transaction tx(db_);
  if (!insert_result(trial_id, r)) return false;  // the transaction rolls back: nothing changed
  tx.commit();
  return true;
}

PlannedTrial TrialStore::planned_trial(std::int64_t trial_id) const {
  Statement s = db_.prepare(fmt::format("SELECT {} FROM trials WHERE id = ?1", kTrialColumns));
  s.bind(1, trial_id);
  if (!s.step())
    throw StorageError(
        fmt::format("database {}: no planned trial with id {}", db_.path(), trial_id));
  return read_trial(s);
}

bool TrialStore::insert_result(std::int64_t trial_id, const StoredResult& r) {
  const std::string trial = fmt::format("trial {}", trial_id);
  check_text(db_, trial, kReasonLimit, r.failure_reason);
  check_text(db_, trial, kNoteLimit, r.note);
  check_text(db_, trial, kOperatorLimit, r.judged_by);
  {
    Statement exists = db_.prepare(
        "SELECT (SELECT count(*) FROM trials WHERE id = ?1), "
        "(SELECT count(*) FROM results WHERE trial_id = ?1)");
    exists.bind(1, trial_id);
    exists.step();
    if (exists.column_int(0) == 0)
      throw StorageError(
          fmt::format("database {}: no planned trial with id {}", db_.path(), trial_id));
    if (exists.column_int(1) != 0) return false;
  }
  Statement s = db_.prepare(
      "INSERT INTO results (trial_id, outcome, failure_reason, wall_time_s, "
      "approach_displacement_mm, approach_tilt_deg, first_contact_finger, first_contact_time_s, "
      "contact_times_s, grasp_forces_n, lift_height_mm, hold_slip_mm, grasp_tilt_deg, "
      "final_tilt_deg, simulated_time_s, solver_messages, note, judged_by, grasp_epsilon, "
      "grasp_volume, grasp_contacts, disturbance, disturbance_passed, pull_plus_x_n, "
      "pull_minus_x_n, pull_plus_y_n, pull_minus_y_n, pull_plus_z_n, pull_minus_z_n) VALUES (?1, "
      "?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, "
      "?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29)");
  s.bind(1, trial_id).bind(2, r.outcome);
  s.bind_text_or_null(3, r.failure_reason);
  s.bind(4, r.wall_time_s).bind(5, r.approach_displacement_mm).bind(6, r.approach_tilt_deg);
  s.bind(7, r.first_contact_finger).bind(8, r.first_contact_time_s);
  s.bind_text_or_null(9, r.contact_times_s);
  s.bind_text_or_null(10, r.grasp_forces_n);
  s.bind(11, r.lift_height_mm).bind(12, r.hold_slip_mm).bind(13, r.grasp_tilt_deg);
  s.bind(14, r.final_tilt_deg).bind(15, r.simulated_time_s).bind(16, r.solver_messages);
  s.bind_text_or_null(17, r.note);
  s.bind_text_or_null(18, r.judged_by);
  s.bind(19, r.grasp_epsilon).bind(20, r.grasp_volume).bind(21, r.grasp_contacts);
  s.bind_text_or_null(22, r.disturbance);
  s.bind(23,
         r.disturbance_passed ? std::optional<int>(*r.disturbance_passed ? 1 : 0) : std::nullopt);
  for (std::size_t k = 0; k < r.pull_held_n.size(); ++k)
    s.bind(24 + static_cast<int>(k), r.pull_held_n[k]);
  s.run();
  return true;
}

std::vector<TrialRecord> TrialStore::trials_of_cell(std::int64_t campaign_id,
                                                    const GraspSetting& setting, double offset_x_mm,
                                                    double offset_y_mm) const {
  Statement s = db_.prepare(fmt::format(
      "SELECT {}, r.trial_id IS NOT NULL, {} FROM trials t LEFT JOIN results r ON r.trial_id = "
      "t.id WHERE t.campaign_id = ?1 AND t.object = ?2 AND t.form = ?3 AND t.approach = ?4 AND "
      "t.params = ?8 AND coalesce(t.engine, '') = ?9 AND abs(t.offset_x_mm - ?5) < ?7 AND "
      "abs(t.offset_y_mm - ?6) < ?7 ORDER BY t.position",
      kTrialColumns, kResultColumns));
  s.bind(1, campaign_id).bind(2, setting.object).bind(3, setting.form).bind(4, setting.approach);
  s.bind(5, offset_x_mm).bind(6, offset_y_mm).bind(7, kOffsetTolMm).bind(8, setting.params);
  s.bind(9, setting.engine);
  std::vector<TrialRecord> out;
  while (s.step()) {
    TrialRecord rec;
    rec.trial = read_trial(s);
    if (s.column_int(kTrialColumnCount) != 0) {
      rec.result = read_result(s, kTrialColumnCount + 1);
      rec.finished_at = s.column_text(kTrialColumnCount + 1 + kFinishedAtColumn);
    }
    out.push_back(std::move(rec));
  }
  return out;
}

std::vector<GraspSetting> TrialStore::settings(std::int64_t campaign_id) const {
  Statement s = db_.prepare(
      "SELECT object, form, approach, params, coalesce(engine, '') FROM trials WHERE campaign_id "
      "= ?1 GROUP BY object, form, approach, params, coalesce(engine, '') ORDER BY "
      "min(position)");
  s.bind(1, campaign_id);
  std::vector<GraspSetting> out;
  while (s.step())
    out.push_back(read_setting(s, 3, 4));
  return out;
}

std::vector<QualityRecord> TrialStore::quality_records(std::int64_t campaign_id) const {
  Statement s = db_.prepare(
      "SELECT t.object, t.form, t.approach, t.params, t.strategy, t.offset_x_mm, t.offset_y_mm, "
      "t.repetition, r.outcome = 'success', r.grasp_epsilon, r.disturbance, r.disturbance_passed, "
      "r.pull_plus_x_n, r.pull_minus_x_n, r.pull_plus_y_n, r.pull_minus_y_n, r.pull_plus_z_n, "
      "r.pull_minus_z_n, coalesce(t.engine, '') FROM trials t JOIN results r ON r.trial_id = "
      "t.id WHERE t.campaign_id = ?1 AND r.outcome != 'error' ORDER BY t.position");
  s.bind(1, campaign_id);
  std::vector<QualityRecord> out;
  while (s.step()) {
    QualityRecord q;
    q.setting = read_setting(s, 3, 18);
    q.strategy = s.column_text(4);
    q.offset_x_mm = s.column_double(5);
    q.offset_y_mm = s.column_double(6);
    q.repetition = static_cast<int>(s.column_int(7));
    q.success = s.column_int(8) != 0;
    q.grasp_epsilon = s.column_double(9);
    q.disturbance = s.column_text(10);
    if (auto passed = s.column_optional_int(11)) q.disturbance_passed = *passed != 0;
    for (std::size_t k = 0; k < q.pull_held_n.size(); ++k)
      q.pull_held_n[k] = s.column_double(12 + static_cast<int>(k));
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<MapCell> TrialStore::success_map(std::int64_t campaign_id,
                                             const std::optional<GraspSetting>& only) const {
  const CampaignProgress p = progress(campaign_id);
  const double step = p.campaign.grid_step_mm.value_or(0.0);
  Statement s = db_.prepare(
      "SELECT t.object, t.form, t.approach, t.offset_x_mm, t.offset_y_mm, t.strategy, r.outcome, "
      "count(*), t.params, coalesce(t.engine, '') FROM trials t LEFT JOIN results r ON "
      "r.trial_id = t.id WHERE t.campaign_id = ?1 AND (?2 IS NULL OR (t.object = ?2 AND t.form = "
      "?3 AND t.approach = ?4 AND t.params = ?5 AND coalesce(t.engine, '') = ?6)) GROUP BY "
      "t.object, t.form, t.approach, t.params, coalesce(t.engine, ''), t.offset_x_mm, "
      "t.offset_y_mm, t.strategy, r.outcome ORDER BY min(t.position)");
  s.bind(1, campaign_id);
  if (only) {
    s.bind(2, only->object).bind(3, only->form).bind(4, only->approach).bind(5, only->params);
    s.bind(6, only->engine);
  } else {
    s.bind(2, nullptr);
  }
  // cells keyed by setting and offset, kept in plan order
  std::vector<MapCell> out;
  std::map<std::tuple<std::string, int, std::string, std::string, std::string, double, double>,
           std::size_t>
      index;
  while (s.step()) {
    GraspSetting g = read_setting(s, 8, 9);
    const double x = s.column_double(3);
    const double y = s.column_double(4);
    auto key = std::make_tuple(g.object, g.form, g.approach, g.params, g.engine, x, y);
    auto it = index.find(key);
    if (it == index.end()) {
      MapCell cell;
      cell.setting = g;
      cell.offset_x_mm = x;
      cell.offset_y_mm = y;
      cell.step_mm = step;
      it = index.emplace(key, out.size()).first;
      out.push_back(std::move(cell));
    }
    MapCell& cell = out[it->second];
    StrategyTally& t = s.column_text(5) == "adaptive" ? cell.adaptive : cell.non_adaptive;
    const int n = static_cast<int>(s.column_int(7));
    t.planned += n;
    if (!s.is_null(6)) count(t, s.column_text(6), n);
  }
  return out;
}

std::vector<std::pair<GraspSetting, StrategyTally>> TrialStore::tallies(
    std::int64_t campaign_id) const {
  Statement s = db_.prepare(
      "SELECT t.object, t.form, t.approach, t.strategy, r.outcome, count(*), t.params, "
      "coalesce(t.engine, '') FROM trials t LEFT JOIN results r ON r.trial_id = t.id WHERE "
      "t.campaign_id = ?1 GROUP BY t.object, t.form, t.approach, t.params, coalesce(t.engine, "
      "''), t.strategy, r.outcome ORDER BY min(t.position), t.strategy");
  s.bind(1, campaign_id);
  std::vector<std::pair<GraspSetting, StrategyTally>> out;
  while (s.step()) {
    GraspSetting g = read_setting(s, 6, 7);
    const std::string strategy = s.column_text(3);
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) {
      return e.first == g && e.second.strategy == strategy;
    });
    if (it == out.end()) {
      out.emplace_back(g, StrategyTally{strategy});
      it = out.end() - 1;
    }
    const int n = static_cast<int>(s.column_int(5));
    it->second.planned += n;
    if (!s.is_null(4)) count(it->second, s.column_text(4), n);
  }
  // settings in plan order, adaptive before non_adaptive within each
  const std::vector<GraspSetting> order = settings(campaign_id);
  auto rank = [&](const GraspSetting& g) {
    return std::find(order.begin(), order.end(), g) - order.begin();
  };
  std::sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return std::make_pair(rank(a.first), a.second.strategy) <
           std::make_pair(rank(b.first), b.second.strategy);
  });
  return out;
}

std::vector<std::pair<std::string, int>> TrialStore::judges(std::int64_t campaign_id) const {
  Statement s = db_.prepare(
      "SELECT r.judged_by, count(*) FROM results r JOIN trials t ON t.id = r.trial_id WHERE "
      "t.campaign_id = ?1 AND r.judged_by IS NOT NULL GROUP BY r.judged_by ORDER BY r.judged_by");
  s.bind(1, campaign_id);
  std::vector<std::pair<std::string, int>> out;
  while (s.step())
    out.emplace_back(s.column_text(0), static_cast<int>(s.column_int(1)));
  return out;
}

std::vector<TrialStore::Pair> TrialStore::pairs(std::int64_t campaign_id) const {
  Statement s = db_.prepare(
      "SELECT a.object, a.form, a.approach, ra.outcome = 'success', rb.outcome = 'success', "
      "a.params, coalesce(a.engine, '') FROM trials a JOIN results ra ON ra.trial_id = a.id "
      "JOIN trials b ON b.campaign_id = a.campaign_id AND b.object = a.object AND b.form = a.form "
      "AND b.approach = a.approach AND b.params = a.params AND coalesce(b.engine, '') = "
      "coalesce(a.engine, '') AND b.offset_x_mm = a.offset_x_mm AND "
      "b.offset_y_mm = a.offset_y_mm AND b.repetition = a.repetition AND b.strategy = "
      "'non_adaptive' "
      "JOIN results rb ON rb.trial_id = b.id "
      "WHERE a.campaign_id = ?1 AND a.strategy = 'adaptive' AND ra.outcome != 'error' AND "
      "rb.outcome != 'error' ORDER BY a.position");
  s.bind(1, campaign_id);
  std::vector<Pair> out;
  while (s.step())
    out.push_back({read_setting(s, 5, 6), s.column_int(3) != 0, s.column_int(4) != 0});
  return out;
}

std::vector<EnginePair> TrialStore::engine_pairs(std::int64_t campaign_id) const {
  Statement s = db_.prepare(fmt::format(
      "SELECT a.object, a.form, a.approach, a.params, a.engine, a.strategy, a.offset_x_mm, "
      "a.offset_y_mm, a.repetition, a.seed, a.id, b.id, ra.outcome, rb.outcome, "
      "ra.failure_reason, rb.failure_reason {} AND ra.outcome != 'error' AND rb.outcome != "
      "'error' ORDER BY a.position, b.position",
      kEnginePairsJoin));
  s.bind(1, campaign_id);
  std::vector<EnginePair> out;
  while (s.step())
    out.push_back(read_engine_pair(s));
  return out;
}

int TrialStore::engine_pair_errors(std::int64_t campaign_id) const {
  Statement s = db_.prepare(fmt::format(
      "SELECT count(*) {} AND (ra.outcome = 'error' OR rb.outcome = 'error')", kEnginePairsJoin));
  s.bind(1, campaign_id);
  s.step();
  return static_cast<int>(s.column_int(0));
}

std::vector<std::pair<std::string, std::vector<double>>> TrialStore::swept_values(
    std::int64_t campaign_id) const {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  Statement s = db_.prepare(
      "SELECT params FROM trials WHERE campaign_id = ?1 GROUP BY params ORDER BY min(position)");
  s.bind(1, campaign_id);
  while (s.step()) {
    for (const auto& [name, value] : decode_params(s.column_text(0))) {
      // an init-capture: clang 14 cannot capture a structured binding
      auto it = std::find_if(out.begin(), out.end(),
                             [&wanted = name](const auto& e) { return e.first == wanted; });
      if (it == out.end()) it = out.emplace(out.end(), name, std::vector<double>{});
      if (std::find(it->second.begin(), it->second.end(), value) == it->second.end())
        it->second.push_back(value);
    }
  }
  return out;
}

QueryResult TrialStore::query(const std::optional<std::string>& campaign,
                              const std::vector<ColumnFilter>& filters,
                              const std::vector<ParamFilter>& params) const {
  const std::vector<std::string> known = trial_results_columns();
  std::string where;
  std::vector<SqlValue> values;
  if (campaign) {
    const CampaignInfo c = require_campaign(*campaign);
    where += "campaign = ? AND revision = ?";
    values.emplace_back(c.name);
    values.emplace_back(static_cast<std::int64_t>(c.revision));
  }
  for (const ColumnFilter& f : filters) {
    if (std::find(known.begin(), known.end(), f.column) == known.end()) {
      std::string list;
      for (const std::string& k : known)
        list += (list.empty() ? "" : ", ") + k;
      throw StorageError(
          fmt::format("query: no column '{}' in trial_results (columns: {})", f.column, list));
    }
    // the column name was checked against the fixed list above, so it is safe to splice
    where += fmt::format("{}{} = ?", where.empty() ? "" : " AND ", f.column);
    values.push_back(filter_value(f));
  }
  Statement s =
      db_.prepare(fmt::format("SELECT * FROM trial_results{}{} ORDER BY campaign, "
                              "revision, position",
                              where.empty() ? "" : " WHERE ", where));
  for (std::size_t i = 0; i < values.size(); ++i)
    s.bind(static_cast<int>(i + 1), values[i]);
  QueryResult out = collect(s);
  if (params.empty()) return out;
  // the swept values are JSON: compared as numbers, by name, here rather than as text in SQL
  const auto column = std::find(out.columns.begin(), out.columns.end(), "params");
  if (column == out.columns.end()) throw StorageError("query: trial_results has no column params");
  const auto k = static_cast<std::size_t>(column - out.columns.begin());
  std::erase_if(out.rows, [&](const std::vector<SqlValue>& row) {
    const auto* text = std::get_if<std::string>(&row[k]);
    return text == nullptr || !params_match(*text, params);
  });
  return out;
}

std::string encode_params(const std::vector<std::pair<std::string, double>>& values) {
  nlohmann::json j = nlohmann::json::object();  // keys sorted
  for (const auto& [name, value] : values)
    j[name] = value;
  return j.dump();
}

std::vector<std::pair<std::string, double>> decode_params(std::string_view json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  std::vector<std::pair<std::string, double>> out;
  if (j.is_discarded() || !j.is_object())
    throw StorageError(fmt::format("trial parameters '{}': not a JSON object", json));
  for (const auto& [name, value] : j.items()) {
    if (!value.is_number())
      throw StorageError(fmt::format("trial parameters '{}': {} is not a number", json, name));
    out.emplace_back(name, value.get<double>());
  }
  return out;
}

std::string params_label(std::string_view json) {
  std::string out;
  for (const auto& [name, value] : decode_params(json))
    out += fmt::format("{}{}={}", out.empty() ? "" : ", ", name, value);
  return out;
}

bool params_match(std::string_view json, const std::vector<ParamFilter>& filters) {
  const auto values = decode_params(json);
  return std::all_of(filters.begin(), filters.end(), [&](const ParamFilter& f) {
    return std::any_of(values.begin(), values.end(),
                       [&](const auto& v) { return v.first == f.name && v.second == f.value; });
  });
}

QueryResult run_readonly_sql(const Database& db, std::string_view sql) {
  Statement s = db.prepare(sql);
  // SQLite counts transaction control (BEGIN, COMMIT, SAVEPOINT, ...) as read-only; a query
  // is a statement that reads and returns columns
  if (!s.is_readonly() || s.column_count() == 0)
    throw StorageError(fmt::format(
        "query --sql: only statements that read and return rows are allowed (SELECT, WITH ...), "
        "not: {}",
        sql));
  return collect(s);
}

}  // namespace graspctl
