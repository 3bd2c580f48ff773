#include "storage/runner_claims.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <climits>
#include <fstream>
#include <sstream>
#include <utility>

namespace graspctl {
namespace {

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name) != 0) return "?";
  name[HOST_NAME_MAX] = '\0';
  return name;
}

std::string boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id.empty() ? "?" : id;
}

constexpr std::string_view kRunnerColumns =
    "r.id, r.campaign_id, r.host, r.boot_id, r.pid, r.start_ticks, r.started_at, "
    "(julianday('now') - julianday(r.heartbeat_at)) * 86400.0, "
    "(SELECT count(*) FROM claims k WHERE k.runner_id = r.id)";

RunnerRecord read_runner(const Statement& s) {
  RunnerRecord r;
  r.id = s.column_int(0);
  r.campaign_id = s.column_int(1);
  r.process.host = s.column_text(2);
  r.process.boot_id = s.column_text(3);
  r.process.pid = s.column_int(4);
  r.process.start_ticks = s.column_int(5);
  r.started_at = s.column_text(6);
  r.heartbeat_age_s = s.column_double(7);
  r.claims = static_cast<int>(s.column_int(8));
  return r;
}

// the runners of one campaign (every campaign: nullopt) but the one with id except
std::vector<RunnerRecord> runners(const Database& db, std::optional<std::int64_t> campaign,
                                  std::int64_t except) {
  Statement s = db.prepare(fmt::format(
      "SELECT {} FROM runners r WHERE (?1 IS NULL OR r.campaign_id = ?1) AND r.id != ?2 ORDER BY "
      "r.id",
      kRunnerColumns));
  s.bind(1, campaign).bind(2, except);
  std::vector<RunnerRecord> out;
  while (s.step())
    out.push_back(read_runner(s));
  return out;
}

}  // namespace

std::vector<RunnerRecord> live_runners(const Database& db, std::int64_t campaign_id,
                                       const ProcessIdentity& self) {
  std::vector<RunnerRecord> out = runners(db, campaign_id, 0);
  std::erase_if(out, [&](const RunnerRecord& r) { return !stale_reason(r, self).empty(); });
  return out;
}

std::optional<std::int64_t> process_start_ticks(std::int64_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  // "PID (COMM) STATE ...": the name may hold blanks and parentheses, so count after the last ')'
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 1));
  std::string state;
  fields >> state;
  // a zombie has ended; only its parent has not yet collected its status
  if (state == "Z" || state == "X" || state == "x") return std::nullopt;
  std::string field;
  for (int i = 4; i <= 22 && fields >> field; ++i) {
    if (i == 22) return std::stoll(field);
  }
  return std::nullopt;
}

ProcessIdentity this_process() {
  ProcessIdentity p;
  p.host = host_name();
  p.boot_id = boot_id();
  p.pid = getpid();
  p.start_ticks = process_start_ticks(p.pid).value_or(0);
  return p;
}

std::string describe(const RunnerRecord& runner) {
  return fmt::format("graspctl pid {} on host {} since {}", runner.process.pid, runner.process.host,
                     runner.started_at);
}

std::string stale_reason(const RunnerRecord& runner, const ProcessIdentity& self,
                         double stale_after_s) {
  const ProcessIdentity& p = runner.process;
  if (p.host == self.host) {
    if (p.boot_id != self.boot_id) return "its host has been restarted since";
    const std::optional<std::int64_t> start = process_start_ticks(p.pid);
    if (!start) return fmt::format("process {} is gone", p.pid);
    if (*start != p.start_ticks)
      return fmt::format("process {} is gone (that id now belongs to a later process)", p.pid);
    return {};
  }
  if (runner.heartbeat_age_s > stale_after_s)
    return fmt::format("its last heartbeat is {:.0f} s old (more than {:.0f} s)",
                       runner.heartbeat_age_s, stale_after_s);
  return {};
}

RunnerClaims::RunnerClaims(Database& db, std::int64_t campaign_id, bool exclusive,
                           ProcessIdentity self, double stale_after_s)
    : db_(db), campaign_id_(campaign_id), self_(std::move(self)), stale_after_s_(stale_after_s) {
  Transaction tx(db_);
  delete_stale();
  if (exclusive) {
    const std::vector<RunnerRecord> running = runners(db_, campaign_id_, 0);
    if (!running.empty()) {
      Statement name = db_.prepare("SELECT name, revision, backend FROM campaigns WHERE id = ?1");
      name.bind(1, campaign_id_);
      name.step();
      throw StorageError(fmt::format(
          "campaign '{}' revision {} is being run by {}; its backend '{}' is one hand, which runs "
          "one run at a time: wait for that run to end, or stop it there",
          name.column_text(0), name.column_int(1), describe(running.front()), name.column_text(2)));
    }
  }
  Statement s = db_.prepare(
      "INSERT INTO runners (campaign_id, host, boot_id, pid, start_ticks) VALUES (?1, ?2, ?3, ?4, "
      "?5)");
  s.bind(1, campaign_id_).bind(2, self_.host).bind(3, self_.boot_id).bind(4, self_.pid);
  s.bind(5, self_.start_ticks);
  s.run();
  id_ = db_.scalar_int("SELECT last_insert_rowid()").value_or(0);
  tx.commit();
}

RunnerClaims::~RunnerClaims() {
  // never throws: a runner that cannot delete its row leaves it to be found stale
  try {
    Transaction tx(db_);
    db_.prepare("DELETE FROM runners WHERE id = ?1").bind(1, id_).run();
    tx.commit();
  } catch (...) {
  }
}

void RunnerClaims::delete_stale() {
  for (RunnerRecord& r : runners(db_, std::nullopt, id_)) {
    std::string reason = stale_reason(r, self_, stale_after_s_);
    if (reason.empty()) continue;
    db_.prepare("DELETE FROM runners WHERE id = ?1").bind(1, r.id).run();
    if (r.campaign_id == campaign_id_) taken_over_.push_back({std::move(r), std::move(reason)});
  }
}

std::vector<RunnerRecord> RunnerClaims::others() const {
  return runners(db_, campaign_id_, id_);
}

std::vector<TakenOver> RunnerClaims::take_taken_over() {
  return std::exchange(taken_over_, {});
}

std::optional<PlannedTrial> RunnerClaims::claim_next() {
  Transaction tx(db_);
  const auto free_trial = [&] {
    Statement s = db_.prepare(
        "SELECT t.id FROM trials t WHERE t.campaign_id = ?1 AND NOT EXISTS (SELECT 1 FROM results "
        "r WHERE r.trial_id = t.id) AND NOT EXISTS (SELECT 1 FROM claims k WHERE k.trial_id = "
        "t.id) ORDER BY t.form DESC, t.position LIMIT 1");
    s.bind(1, campaign_id_);
    return s.step() ? std::optional<std::int64_t>(s.column_int(0)) : std::nullopt;
  };
  std::optional<std::int64_t> id = free_trial();
  if (!id) {
    delete_stale();
    id = free_trial();
  }
  if (!id) return std::nullopt;
  db_.prepare("INSERT INTO claims (trial_id, runner_id) VALUES (?1, ?2)")
      .bind(1, *id)
      .bind(2, id_)
      .run();
  PlannedTrial trial = TrialStore(db_).planned_trial(*id);
  tx.commit();
  return trial;
}

bool RunnerClaims::store(std::int64_t trial_id, const StoredResult& result) {
  Transaction tx(db_);
  const bool stored = TrialStore(db_).insert_result(trial_id, result);
  db_.prepare("DELETE FROM claims WHERE trial_id = ?1 AND runner_id = ?2")
      .bind(1, trial_id)
      .bind(2, id_)
      .run();
  db_.prepare(
         "UPDATE runners SET heartbeat_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?1")
      .bind(1, id_)
      .run();
  tx.commit();
  return stored;
}

void RunnerClaims::release(std::int64_t trial_id) {
  Transaction tx(db_);
  db_.prepare("DELETE FROM claims WHERE trial_id = ?1 AND runner_id = ?2")
      .bind(1, trial_id)
      .bind(2, id_)
      .run();
  tx.commit();
}

void RunnerClaims::heartbeat() {
  Transaction tx(db_);
  db_.prepare(
         "UPDATE runners SET heartbeat_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?1")
      .bind(1, id_)
      .run();
  tx.commit();
}

std::pair<int, int> RunnerClaims::planned_and_unfinished() const {
  Statement s = db_.prepare(
      "SELECT count(*), count(*) - count(r.trial_id) FROM trials t LEFT JOIN results r ON "
      "r.trial_id = t.id WHERE t.campaign_id = ?1");
  s.bind(1, campaign_id_);
  s.step();
  return {static_cast<int>(s.column_int(0)), static_cast<int>(s.column_int(1))};
}

int RunnerClaims::claimed_by_others() const {
  Statement s = db_.prepare(
      "SELECT count(*) FROM claims k JOIN trials t ON t.id = k.trial_id WHERE t.campaign_id = ?1 "
      "AND k.runner_id != ?2");
  s.bind(1, campaign_id_).bind(2, id_);
  s.step();
  return static_cast<int>(s.column_int(0));
}

}  // namespace graspctl
