#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cluster/mpi_campaign.hpp"
#include "console/version.hpp"
#include "trials/campaign.hpp"

namespace graspctl::cluster {
namespace {

// a count of threads: decimal digits only, so that "-3" is not wrapped or read as a flag's value
CLI::Validator thread_count() {
  return CLI::Validator(
      [](const std::string& value) -> std::string {
        const bool digits = !value.empty() && value.size() <= 6 &&
                            value.find_first_not_of("0123456789") == std::string::npos;
        if (digits) return {};
        return fmt::format("expected a number of threads from 0 up, found '{}'", value);
      },
      "THREADS");
}

}  // namespace

std::optional<MpiRunOptions> parse_command_line(int argc, const char* const* argv,
                                                std::ostream& out, std::ostream& err, int& status) {
  CLI::App app{
      "graspctl-mpi: one graspctl campaign across the ranks of an MPI job (run it under mpirun "
      "or srun). Rank 0 alone opens the trial database, stores the plan and every result; the "
      "other ranks run the trials they are sent (docs/cluster.md).",
      "graspctl-mpi"};
  const std::string version =
      fmt::format("graspctl-mpi {} (commit {})", graspctl::version(), git_commit());
  app.set_version_flag("--version", version, "Print the version and the git commit");
  MpiRunOptions o;
  app.add_option("file", o.file, "A campaign file (TOML, see docs/campaigns.md)");
  app.add_option(
      "--preset", o.preset, "A shipped campaign: " + [] {
        std::string l;
        for (const auto& n : Campaign::preset_names())
          l += (l.empty() ? "" : ", ") + n;
        return l;
      }());
  app.add_option("--db", o.db,
                 "The trial database on rank 0's node (default: $GRASPCTL_DB, else graspctl.db "
                 "in rank 0's working directory)");
  app.add_option("--jobs,-j", o.jobs,
                 "Trial threads per rank (default: the node's cores shared by its ranks)")
      ->check(thread_count());
  app.add_option("--rank0-jobs", o.rank0_jobs,
                 "Rank 0's trial threads (default: as --jobs; 0: rank 0 only stores and serves)")
      ->check(thread_count());
  app.add_flag("--new-revision", o.new_revision,
               "Store a changed plan under an existing name as its next revision");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    status = 0;
    return std::nullopt;
  } catch (const CLI::CallForVersion&) {
    out << version << "\n";
    status = 0;
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    err << "graspctl-mpi: " << e.what() << "\nRun 'graspctl-mpi --help' for usage.\n";
    status = 2;
    return std::nullopt;
  }
  if (o.file.empty() == o.preset.empty()) {
    err << "graspctl-mpi: give either a campaign file or --preset NAME\n"
        << "Run 'graspctl-mpi --help' for usage.\n";
    status = 2;
    return std::nullopt;
  }
  return o;
}

}  // namespace graspctl::cluster
