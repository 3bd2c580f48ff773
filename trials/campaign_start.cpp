#include "trials/campaign_start.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <system_error>
#include <thread>

#include "controller/errors.hpp"
#include "storage/database.hpp"
#include "trials/backend.hpp"
#include "trials/runner.hpp"

namespace graspctl {

Campaign checked_campaign(const std::string& file, const std::string& preset) {
  Campaign campaign = file.empty() ? Campaign::preset(preset) : Campaign::from_file(file);
  check_campaign(campaign);
  return campaign;
}

namespace {

// removes a database file that holds no campaign, with the files SQLite keeps beside it: one that
// a stopped start created; a file another run has stored a campaign in meanwhile is kept
void remove_if_unused(const std::filesystem::path& db) {
  {
    Database wdb = Database::open(db, Database::Mode::kReadWrite);
    if (!TrialStore(wdb).list_campaigns().empty()) return;
  }
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(db.string() + suffix, ec);
}

}  // namespace

CampaignStart start_campaign(const std::filesystem::path& db, const Campaign& campaign,
                             Revision revision, const std::atomic<bool>* stop) {
  std::error_code ec;
  const bool existed = db == ":memory:" || std::filesystem::exists(db, ec);
  std::string stopped;
  CampaignStart s;
  {
    Database wdb = Database::open(db, Database::Mode::kCreate);
    TrialStore store(wdb);
    try {
      const PreparedCampaign prepared = prepare_campaign(store, campaign, revision, stop);
      s.info = prepared.info;
      s.created = prepared.created;
      s.progress = store.progress(s.info.id);
      s.real_hand = is_real_hand(s.info.backend);
    } catch (const StoppedError& e) {
      stopped = e.what();
    }
  }
  if (stopped.empty()) return s;
  // closed first, so that SQLite has removed its -wal and -shm files
  if (!existed) remove_if_unused(db);
  throw StoppedError(stopped);
}

CampaignStart resume_campaign(const std::filesystem::path& db, const std::string& name) {
  Database wdb = Database::open(db, Database::Mode::kReadWrite);
  TrialStore store(wdb);
  CampaignStart s;
  s.info = store.require_campaign(name);
  s.progress = store.progress(s.info.id);
  s.real_hand = is_real_hand(s.info.backend);
  return s;
}

int workers_within_address_space() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return std::numeric_limits<int>::max();
  std::uint64_t mapped_kib = 0;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.starts_with("VmSize:")) mapped_kib = std::strtoull(line.c_str() + 7, nullptr, 10);
  const std::uint64_t mapped = mapped_kib << 10U;
  if (mapped >= limit.rlim_cur) return 0;
  const std::uint64_t room = (limit.rlim_cur - mapped) / kWorkerAddressSpace;
  return static_cast<int>(std::min<std::uint64_t>(room, std::numeric_limits<int>::max()));
}

WorkerCount campaign_workers(const CampaignStart& start, int jobs) {
  if (start.real_hand) return {1, ""};
  WorkerCount out;
  const int asked =
      jobs > 0 ? jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  // no more than it has trials to run
  out.workers = std::max(1, std::min(asked, start.progress.planned - start.progress.done));
  const int room = workers_within_address_space();
  if (room < 1)
    throw ConfigError(fmt::format(
        "the address-space limit of this process (ulimit -v) leaves no room for a worker, which "
        "needs about {} MiB; raise the limit",
        kWorkerAddressSpace >> 20U));
  if (out.workers > room) {
    out.note = fmt::format(
        "starting {} worker{} instead of {}: the address-space limit of this process (ulimit "
        "-v) leaves room for {} (about {} MiB each)",
        room, room == 1 ? "" : "s", std::min(asked, out.workers), room, kWorkerAddressSpace >> 20U);
    out.workers = room;
  }
  return out;
}

}  // namespace graspctl
