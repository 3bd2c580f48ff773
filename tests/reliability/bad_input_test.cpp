// Every bad input refused, through the binary: a table of bad inputs across every command, each
// run in a folder with a real database and input files. Each must exit with status 2, say what
// is wrong naming the file, line or field (the table gives what the message must hold), change no
// file and leave none behind (every file of the folder compared byte for byte before and after),
// not crash and not hang (a deadline). The test counts the inputs and prints every one that fails.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tests/reliability/child.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// a file an input brings: its text, or one of the special kinds
constexpr const char* kFifo = "<fifo>";
constexpr const char* kFolder = "<folder>";
constexpr const char* kHuge = "<5 MiB>";

struct BadInput {
  std::vector<std::string> args;             // "{d}" stands for the folder, "{db}" for its database
  std::map<std::string, std::string> files;  // made in the folder before the run
  std::vector<std::string> needles;          // what the message must say
};

// a campaign file whose line 5 is the line given (a comment if empty), on a one-cell grid
std::string campaign_line5(const std::string& line5, const std::string& tail = "") {
  return "name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n" +
         (line5.empty() ? std::string("# nothing") : line5) +
         "\n[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n" + tail;
}

BadInput run_file(const std::string& text, std::vector<std::string> needles) {
  return {{"campaign", "run", "{d}/c.toml", "--db", "{d}/new.db"},
          {{"c.toml", text}},
          std::move(needles)};
}

// a hand model: the shipped one with one line replaced (text -> replacement)
std::string hand_with(const std::string& from, const std::string& to) {
  std::string text = read_file(std::string(GRASPCTL_SOURCE_DIR) + "/data/hands/dlr_hit2.toml");
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the hand model");
  return text.replace(at, from.size(), to);
}

std::string objects_with(const std::string& from, const std::string& to) {
  std::string text = read_file(std::string(GRASPCTL_SOURCE_DIR) + "/data/objects.toml");
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the catalogue");
  return text.replace(at, from.size(), to);
}

std::vector<BadInput> campaign_file_inputs() {
  const std::string long_label(300, 'x');
  return {
      run_file("name = ", {"c.toml:1:"}),
      run_file(campaign_line5("sead = 3"), {"c.toml:5:1: sead: unknown key"}),
      run_file("objects = [\"glue_stick\"]\n[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:", "name: missing"}),
      run_file("name = \"a b\"\n" + campaign_line5("").substr(campaign_line5("").find('\n') + 1),
               {"c.toml:1:", "name"}),
      run_file(campaign_line5("repetitions = 0"), {"c.toml:5:", "repetitions"}),
      run_file(campaign_line5("repetitions = \"x\""), {"c.toml:5:", "repetitions"}),
      run_file(campaign_line5("repetitions = 1001"), {"c.toml:5:", "repetitions"}),
      run_file(campaign_line5("seed = -1"), {"c.toml:5:", "seed"}),
      run_file(campaign_line5("seed = 99999999999999999999"), {"c.toml:5:"}),
      run_file(campaign_line5("seed = 1.5"), {"c.toml:5:", "seed"}),
      run_file(campaign_line5("label = " + std::string("\"") + long_label + "\""),
               {"c.toml:5:", "label", "at most 200 bytes"}),
      run_file(campaign_line5("label = \"red \\u001b[31m\""),
               {"c.toml:5:", "label", "control character"}),
      run_file(campaign_line5("description = \"" + std::string(5000, 'd') + "\""),
               {"c.toml:5:", "description", "at most 4000 bytes"}),
      run_file(campaign_line5("operator = \"" + std::string(100, 'o') + "\""),
               {"c.toml:5:", "operator", "at most 64 bytes"}),
      run_file(campaign_line5("label = 5"), {"c.toml:5:", "label", "expected a string"}),
      run_file(campaign_line5("backend = \"xyz\""), {"c.toml:5:", "backend"}),
      run_file(campaign_line5("backend = \"can:nosuch0\""), {"can:nosuch0"}),
      run_file(campaign_line5("strategies = [\"sometimes\"]"), {"c.toml:5:", "strategies"}),
      run_file(campaign_line5("strategies = [\"adaptive\", \"adaptive\"]"),
               {"c.toml:5:", "listed twice"}),
      run_file(campaign_line5("strategies = []"), {"c.toml:5:", "strategies"}),
      run_file(campaign_line5("[random]\ncount = 3\nradius_mm = 5"),
               {"c.toml:", "exactly one of [grid]"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n",
               {"c.toml:", "grid"}),
      run_file("name = \"c\"\nobjects = [\"nosuch\"]\nforms = [2]\napproaches = [\"top\"]\n[grid]\n"
               "x_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:2:", "nosuch"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [4]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:3:", "forms"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"bottom\"]\n"
               "[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:4:", "approaches"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 0\n",
               {"c.toml:8:", "grid.step_mm"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [10, -10]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:6:", "grid.x_mm", "empty"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [0, 100]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:6:", "x_mm", "reach"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:6:", "grid.x_mm"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[random]\ncount = 0\nradius_mm = 5\n",
               {"c.toml:6:", "random.count"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[random]\ncount = 3\nradius_mm = -5\n",
               {"c.toml:7:", "random.radius_mm"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[random]\ncount = 3\nradius_mm = 80\n",
               {"c.toml:7:", "random.radius_mm", "reach"}),
      run_file("name = \"c\"\n[[grasps]]\nobject = \"glue_stick\"\nobjects = [\"spray_bottle\"]\n"
               "forms = [2]\napproaches = [\"top\"]\n[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\n"
               "step_mm = 10\n",
               {"c.toml:", "grasps[0]", "object"}),
      run_file("name = \"c\"\n[[grasps]]\nobject = \"nosuch\"\nforms = [2]\napproaches = "
               "[\"top\"]\n[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:3:", "nosuch"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[[grasps]]\nobject = \"glue_stick\"\nforms = [2]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:", "not both"}),
      run_file(campaign_line5("", "[controller]\nnosuch = 1\n"), {"c.toml:11:", "nosuch"}),
      run_file(campaign_line5("", "[controller]\ngrasp_stiffness = -5\n"),
               {"c.toml:11:", "grasp_stiffness"}),
      run_file(campaign_line5("", "[controller]\ngrasp_stiffness = \"high\"\n"),
               {"c.toml:11:", "grasp_stiffness"}),
      run_file(campaign_line5("", "[sweep]\nobject.frictio = [0.5]\n"),
               {"c.toml:11:", "object.frictio"}),
      run_file(campaign_line5("", "[sweep]\n\"object.friction\" = []\n"), {"c.toml:11:", "empty"}),
      run_file(campaign_line5("", "[sweep]\n\"object.friction\" = [2]\n"),
               {"c.toml:11:", "object.friction"}),
      run_file(campaign_line5("", "[sweep]\n\"trial.max_tilt\" = [0.1]\n"),
               {"c.toml:11:", "trial.max_tilt"}),
      run_file(campaign_line5("", "[controller]\nclosing_speed = 9007199254740993\n"),
               {"c.toml:11:17:", "beyond 2^53"}),
      run_file(campaign_line5("", "[controller]\ncontact_window = 9223372036854775807\n"),
               {"c.toml:11:18:", "beyond 2^53"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[grid]\nx_mm = [-9007199254740993, 10]\ny_mm = [0, 0]\nstep_mm = 10\n",
               {"c.toml:6:9:", "grid.x_mm", "beyond 2^53"}),
      run_file("name = \"c\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n"
               "[random]\ncount = 3\nradius_mm = 9007199254740993\n",
               {"c.toml:7:13:", "random.radius_mm", "beyond 2^53"}),
      run_file(campaign_line5("", "[sweep]\ncontroller.closing_speed = [0.02, 9007199254740993]\n"),
               {"c.toml:11:35:", "beyond 2^53"}),
      run_file(campaign_line5("", "[sweep]\nphysics.step = [0.0005, 0.0004]\n"),
               {"c.toml:11:25:", "physics.step = 0.0004 cannot run", "not a whole multiple"}),
      run_file(campaign_line5("", "[controller]\ncycle_period = 0.0007\n"),
               {"c.toml:11:", "not a whole multiple"}),
      run_file(campaign_line5("", "[controller]\ncontroller.closing_speed = 0.02\n"),
               {"c.toml:11:", "bare name"}),
      run_file(campaign_line5("", "[controller]\n\"physics.step\" = 0.0005\n"),
               {"c.toml:11:", "swept in [sweep]"}),
      run_file(campaign_line5("", "[sweep]\ncontroller = [0.3]\n"),
               {"c.toml:11:", "'controller': that is a group"}),
      run_file(campaign_line5("", "[sweep]\n\"\" = [1]\n"),
               {"c.toml:11:", "an empty parameter name"}),
      run_file(campaign_line5("", "[disturbance]\nkind = \"bump\"\nmove_threshold_mm = 0.05\n"),
               {"c.toml:12:", "move_threshold_mm", "0.1 to 50 mm", "found 0.05"}),
      run_file(campaign_line5("backend = \"emulator\""), {"terminal"}),
      {{"campaign", "run", "{d}/emu.toml", "--db", "{d}/new.db", "--jobs", "2"},
       {{"emu.toml", campaign_line5("backend = \"emulator\"")}},
       {"--jobs 2", "one hand"}},
      {{"campaign", "run", "{d}/missing.toml", "--db", "{d}/new.db"}, {}, {"missing.toml"}},
      {{"campaign", "run", "{d}/folder.toml", "--db", "{d}/new.db"},
       {{"folder.toml", kFolder}},
       {"folder.toml", "folder"}},
      {{"campaign", "run", "{d}/fifo.toml", "--db", "{d}/new.db"},
       {{"fifo.toml", kFifo}},
       {"fifo.toml"}},
      {{"campaign", "run", "{d}/huge.toml", "--db", "{d}/new.db"},
       {{"huge.toml", kHuge}},
       {"huge.toml"}},
      {{"campaign", "run", "/dev/zero", "--db", "{d}/new.db"}, {}, {"/dev/zero"}},
  };
}

std::vector<BadInput> campaign_command_inputs() {
  return {
      {{"campaign", "run", "--db", "{db}"}, {}, {"either a campaign file or --preset"}},
      {{"campaign", "run", "--preset", "nosuch", "--db", "{db}"}, {}, {"nosuch"}},
      {{"campaign", "run", "{d}/small.toml", "--preset", "demo", "--db", "{db}"},
       {},
       {"either a campaign file or --preset"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{db}", "--jobs", "-1"}, {}, {"--jobs"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{db}", "--jobs", "many"}, {}, {"--jobs"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{db}", "--operator", std::string(65, 'o')},
       {},
       {"--operator", "at most 64 bytes"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{db}", "--operator", "a\tb"},
       {},
       {"--operator", "control character"}},
      {{"campaign", "run", "{d}/changed.toml", "--db", "{db}"},
       {{"changed.toml", short_campaign("small", 2, 2)}},
       {"campaign 'small': revision 1 is stored with a different plan"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{d}"}, {}, {"is a directory"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{d}/text.db"},
       {{"text.db", "not a database at all\n"}},
       {"text.db", "not a graspctl database"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{d}/nodir/new.db"}, {}, {"nodir"}},
      {{"campaign", "run", "{d}/small.toml", "--db", "{db}", "--new-revision"},
       {},
       {"revision 1 is stored with this same plan"}},
      {{"campaign", "show", "nosuch", "--db", "{db}"}, {}, {"nosuch"}},
      {{"campaign", "show", "small", "--revision", "-1", "--db", "{db}"}, {}, {"--revision"}},
      {{"campaign", "show", "small", "--revision", "0", "--db", "{db}"}, {}, {"--revision"}},
      {{"campaign", "show", "small", "--revision", "7", "--db", "{db}"}, {}, {"revision 7"}},
      {{"campaign", "show", "", "--db", "{db}"}, {}, {"a campaign name"}},
      {{"campaign", "show", "--db", "{db}"}, {}, {"name"}},
      {{"campaign", "list", "--db", "{d}/missing.db"}, {}, {"missing.db", "no such file"}},
      {{"campaign", "list", "--db", "{d}/text.db"},
       {{"text.db", "not a database at all\n"}},
       {"text.db", "not a graspctl database"}},
      {{"campaign", "list", "--db", "{d}/empty.db"}, {{"empty.db", ""}}, {"empty.db", "empty"}},
      {{"campaign", "list", "--db", "{d}"}, {}, {"is a directory"}},
      {{"campaign", "list", "--db", "{db}", "--csv"}, {}, {"--csv"}},
      {{"campaign"}, {}, {"campaign: a subcommand is required"}},
      {{"campaign", "nosuch"}, {}, {"'nosuch' is not a subcommand"}},
  };
}

std::vector<BadInput> reader_inputs() {
  return {
      {{"summary", "--db", "{db}", "--campaign", ""}, {}, {"--campaign", "a campaign name"}},
      {{"summary", "--db", "{db}", "--campaign", "nosuch"}, {}, {"nosuch"}},
      {{"summary", "--db", "{db}", "--json", "--csv"}, {}, {"--csv"}},
      {{"summary", "--db", "{d}/missing.db"}, {}, {"missing.db"}},
      {{"summary", "--db", "{db}", "extra"}, {}, {"extra"}},
      {{"query", "--db", "{db}", "form=abc"}, {}, {"form=abc", "whole numbers"}},
      {{"query", "--db", "{db}", "form=2.5"}, {}, {"form=2.5", "whole numbers"}},
      {{"query", "--db", "{db}", "seed=-"}, {}, {"seed=-"}},
      {{"query", "--db", "{db}", "repetition="}, {}, {"repetition="}},
      {{"query", "--db", "{db}", "offset_x_mm=ten"}, {}, {"offset_x_mm=ten", "numbers"}},
      {{"query", "--db", "{db}", "offset_x_mm=nan"}, {}, {"offset_x_mm=nan"}},
      {{"query", "--db", "{db}", "outcome=sucess"}, {}, {"outcome=sucess", "success"}},
      {{"query", "--db", "{db}", "strategy=adaptiv"}, {}, {"strategy=adaptiv"}},
      {{"query", "--db", "{db}", "approach=bottom"}, {}, {"approach=bottom"}},
      {{"query", "--db", "{db}", "nosuch=1"}, {}, {"nosuch"}},
      {{"query", "--db", "{db}", "params=0.3"}, {}, {"params=0.3", "a JSON object"}},
      {{"query", "--db", "{db}", "=1"}, {}, {"'=1' is not a filter"}},
      {{"query", "--db", "{db}", "justtext"}, {}, {"'justtext' is not a filter"}},
      {{"query", "--db", "{db}", "--sql", ""}, {}, {"--sql is empty"}},
      {{"query", "--db", "{db}", "--sql", " ; "}, {}, {"--sql is empty"}},
      {{"query", "--db", "{db}", "--sql", "SELECT 1; DELETE FROM results"},
       {},
       {"more than one statement"}},
      {{"query", "--db", "{db}", "--sql", "SELECT 1; SELECT 2"}, {}, {"more than one statement"}},
      {{"query", "--db", "{db}", "--sql", "DELETE FROM results"},
       {},
       {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "DROP TABLE results"},
       {},
       {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "UPDATE results SET note = 'x'"},
       {},
       {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "INSERT INTO campaigns (name) VALUES ('x')"},
       {},
       {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "SELECT nosuch FROM results"}, {}, {"nosuch"}},
      {{"query", "--db", "{db}", "--sql", "SELEKT 1"}, {}, {"SELEKT"}},
      {{"query", "--db", "{db}", "--sql", "ATTACH '{d}/other.db' AS o"}, {}, {"ATTACH"}},
      {{"query", "--db", "{db}", "--sql", "PRAGMA query_only = 0"}, {}, {"query_only"}},
      {{"query", "--db", "{db}", "--sql", "PRAGMA user_version = 7"},
       {},
       {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "VACUUM INTO '{d}/copy.db'"},
       {},
       {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "BEGIN"}, {}, {"--sql", "only statements that read"}},
      {{"query", "--db", "{db}", "--sql", "SELECT 1", "--campaign", "small"},
       {},
       {"--sql takes no --campaign"}},
      {{"query", "--db", "{db}", "--sql", "SELECT 1", "form=2"}, {}, {"--sql takes no"}},
      {{"query", "--db", "{db}", "--campaign", ""}, {}, {"a campaign name"}},
      {{"query", "--db", "{db}", "--campaign", "nosuch"}, {}, {"nosuch"}},
      {{"query", "--db", "{db}", "--json", "--csv"}, {}, {"--csv"}},
      {{"query", "--db", "{d}/missing.db"}, {}, {"missing.db"}},
  };
}

std::vector<BadInput> export_inputs() {
  return {
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--out", "{db}"},
       {},
       {"--out", "the database"}},
      {{"export", "json", "--db", "{db}", "--campaign", "small", "--out", "{db}-wal"},
       {},
       {"--out"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--out", "{d}/./small.db"},
       {},
       {"--out"}},
      {{"export", "panel", "--db", "{db}", "--campaign", "small", "--out", "{db}"}, {}, {"--out"}},
      {{"export", "map", "--db", "{db}", "--campaign", "small", "--out", "{db}"}, {}, {"--out"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "nosuch", "--out", "{d}/x.csv"},
       {},
       {"nosuch"}},
      {{"export", "csv", "--db", "{db}", "--out", "{d}/x.csv"}, {}, {"--campaign"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small"}, {}, {"--out"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--out", "{d}"}, {}, {"{d}"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--out", "{d}/nodir/x.csv"},
       {},
       {"nodir"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--param", "nosuch=1", "--out",
        "{d}/x.csv"},
       {},
       {"nosuch"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--param", "trial.hold_time=abc",
        "--out", "{d}/x.csv"},
       {},
       {"--param"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--param", "trial.hold_time=7",
        "--out", "{d}/x.csv"},
       {},
       {"trial.hold_time"}},
      {{"export", "map", "--db", "{db}", "--campaign", "small", "--form", "4", "--out",
        "{d}/m.png"},
       {},
       {"--form"}},
      {{"export", "map", "--db", "{db}", "--campaign", "small", "--object", "nosuch", "--out",
        "{d}/m.png"},
       {},
       {"nosuch"}},
      {{"export", "map", "--db", "{db}", "--campaign", "small", "--approach", "bottom", "--out",
        "{d}/m.png"},
       {},
       {"--approach"}},
      {{"export", "map", "--db", "{db}", "--campaign", "small", "--size", "0", "--out",
        "{d}/m.png"},
       {},
       {"--size"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--param", "object.friction=0.4",
        "--param", "object.friction=0.9", "--out", "{d}/x.csv"},
       {},
       {"object.friction is given twice"}},
      {{"export", "csv", "--db", "{db}", "--campaign", "small", "--out", "-"}, {}, {"--out -"}},
      {{"export", "map", "--db", "{db}", "--campaign", "small", "--out", "{d}/m.jpg"},
       {},
       {"ending in .png"}},
      {{"export", "xml"}, {}, {"'xml' is not a subcommand"}},
      {{"export"}, {}, {"a subcommand is required"}},
  };
}

std::vector<BadInput> trial_inputs() {
  return {
      {{"trial", "--object", "nosuch"}, {}, {"nosuch"}},
      {{"trial", "--form", "4"}, {}, {"--form"}},
      {{"trial", "--form", "two"}, {}, {"--form"}},
      {{"trial", "--approach", "bottom"}, {}, {"--approach"}},
      {{"trial", "--strategy", "sometimes"}, {}, {"--strategy"}},
      {{"trial", "--offset", "1000,0"}, {}, {"--offset"}},
      {{"trial", "--offset", "abc"}, {}, {"--offset"}},
      {{"trial", "--offset", "10"}, {}, {"--offset"}},
      {{"trial", "--offset=nan,0"}, {}, {"--offset"}},
      {{"trial", "--seed", "-1"}, {}, {"--seed"}},
      {{"trial", "--seed", "99999999999999999999999"}, {}, {"--seed"}},
      {{"trial", "--seed", "1e3"}, {}, {"--seed"}},
      {{"trial", "--param", "nosuch=1"}, {}, {"nosuch"}},
      {{"trial", "--param", "controller.grasp_stiffness=-5"}, {}, {"grasp_stiffness"}},
      {{"trial", "--param", "closing_speed"}, {}, {"--param"}},
      {{"trial", "--param", "trial.max_tilt=0.1"}, {}, {"trial.max_tilt"}},
      {{"trial", "--objects", "/dev/zero"}, {}, {"/dev/zero"}},
      {{"trial", "--objects", "{d}/fifo.toml"}, {{"fifo.toml", kFifo}}, {"fifo.toml"}},
      {{"trial", "--objects", "{d}/missing.toml"}, {}, {"missing.toml"}},
      {{"trial", "--objects", "{d}/o.toml"},
       {{"o.toml", objects_with("diameter_mm = 30", "diameter_mm = 1e300")}},
       {"o.toml:", "diameter_mm"}},
      {{"trial", "--objects", "{d}/o.toml"},
       {{"o.toml", objects_with("mass_g = 40", "mass_g = -40")}},
       {"o.toml:", "mass_g"}},
      {{"trial", "--objects", "{d}/o.toml"},
       {{"o.toml", objects_with("shape = \"cylinder\"\ndiameter_mm = 30",
                                "shape = \"cone\"\ndiameter_mm = 30")}},
       {"o.toml:", "shape"}},
      {{"trial", "--objects", "{d}/o.toml"}, {{"o.toml", "[[objects]\n"}}, {"o.toml:1:"}},
      {{"trial", "--hand", "{d}/h.toml"}, {{"h.toml", "name = \n"}}, {"h.toml:1:"}},
      {{"trial", "--hand", "{d}/h.toml"},
       {{"h.toml", hand_with("tip_radius = 0.009", "tip_radius = nan")}},
       {"h.toml:", "tip_radius"}},
      {{"trial", "--trace", "{d}/o.toml", "--objects", "{d}/o.toml"},
       {{"o.toml", read_file(std::string(GRASPCTL_SOURCE_DIR) + "/data/objects.toml")}},
       {"--trace"}},
      {{"trial", "--snapshot", "{d}/s.png", "--at", "sometime"}, {}, {"--at"}},
      {{"trial", "--at", "1"}, {}, {"--at"}},
      {{"trial", "--trace", "{d}/nodir/t.csv"}, {}, {"nodir"}},
      {{"trial", "--snapshot", "{d}/same.png", "--plot", "{d}/same.png"}, {}, {"--plot"}},
      {{"trial", "--param", "closing_speed=0.02", "--param", "controller.closing_speed=0.9"},
       {},
       {"controller.closing_speed is given twice"}},
      {{"trial", "--disturbance-magnitude", "3"}, {}, {"--disturbance-magnitude", "--disturbance"}},
      {{"trial", "--hand", "{d}/h.toml"},
       {{"h.toml", hand_with("tip_radius = 0.009", "tip_radius = 9007199254740993")}},
       {"h.toml:", "tip_radius", "beyond 2^53"}},
      {{"trial", "--objects", "{d}/o.toml"},
       {{"o.toml", objects_with("mass_g = 40", "mass_g = 9223372036854775807")}},
       {"o.toml:", "mass_g", "beyond 2^53"}},
      {{"trial", "--trace", "{d}/t.txt"}, {}, {"--trace", "ending in .csv"}},
      {{"trial", "--snapshot", "{d}/s.jpg"}, {}, {"--snapshot", "ending in .png"}},
  };
}

std::vector<BadInput> other_inputs() {
  return {
      {{"nosuch"}, {}, {"nosuch"}},
      {{"--nosuch-flag"}, {}, {"--nosuch-flag"}},
      {{"hand-model", "--file", "/dev/zero"}, {}, {"/dev/zero"}},
      {{"hand-model", "--file", "{d}/folder"}, {{"folder", kFolder}}, {"folder"}},
      {{"hand-model", "--file", "{d}/missing.toml"}, {}, {"missing.toml"}},
      {{"hand-model", "--file", "{d}/h.toml"},
       {{"h.toml", hand_with("lower_deg = -15.0", "lower_deg = 20.0")}},
       {"h.toml:", "lower_deg"}},
      {{"hand-model", "--file", "{d}/h.toml"},
       {{"h.toml", hand_with("tip_radius = 0.009", "tip_radius = nan")}},
       {"h.toml:", "tip_radius"}},
      {{"hand-model", "--file", "{d}/h.toml"},
       {{"h.toml", hand_with("mass = 1.20", "mass = \"heavy\"")}},
       {"h.toml:", "mass"}},
      {{"hand-model", "--file", "{d}/h.toml"},
       {{"h.toml", hand_with("open_gap = 0.120", "open_gap = 0.120\nnosuch = 1")}},
       {"h.toml:", "nosuch"}},
      {{"experiment", "nosuch"}, {}, {"'nosuch' is not a subcommand"}},
      {{"experiment"}, {}, {"a subcommand is required"}},
      {{"experiment", "springs", "--param", "nosuch=1"}, {}, {"nosuch"}},
      {{"experiment", "springs", "--out", "{d}"}, {}, {"{d}"}},
      {{"experiment", "collision", "--out", "{d}/nodir/x.csv"}, {}, {"nodir"}},
      {{"parameters", "--nosuch"}, {}, {"--nosuch"}},
      {{"parameters", "extra"}, {}, {"extra"}},
      {{"console", "--db", "{db}", "--log", "{db}"}, {}, {"--log"}},
      {{"console", "--db", "{db}", "--poll-ms", "0"}, {}, {"--poll-ms"}},
      {{"console", "--db", "{db}", "--operator", std::string(65, 'o')}, {}, {"--operator"}},
      {{"hand", "status"}, {}, {"--iface"}},
      {{"hand", "nosuch"}, {}, {"'nosuch' is not a subcommand"}},
      {{"hand", "status", "--iface", "nosuch0"}, {}, {"nosuch0"}},
      {{"hand", "status", "--iface", "can0", "--timeout-ms", "-5"}, {}, {"--timeout-ms"}},
      {{"hand-emulator", "--iface", "vcan0", "--rate", "0"}, {}, {"--rate"}},
      {{"hand-emulator"}, {}, {"--iface"}},
  };
}

void make_file(const std::filesystem::path& path, const std::string& content) {
  if (content == kFolder) {
    std::filesystem::create_directory(path);
  } else if (content == kFifo) {
    ASSERT_EQ(mkfifo(path.c_str(), 0644), 0);
  } else if (content == kHuge) {
    std::ofstream(path) << std::string(5U << 20U, '#');
  } else {
    std::ofstream(path) << content;
  }
}

std::string expand(std::string text, const std::filesystem::path& dir) {
  for (auto [from, to] : {std::pair<std::string, std::string>{"{db}", (dir / "small.db").string()},
                          {"{d}", dir.string()}})
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  return text;
}

TEST(BadInput, EveryOneIsRefusedNamingWhatIsWrongAndChangingNothing) {
  TempDir base;
  std::ofstream(base / "small.toml") << short_campaign("small", 2, 1);
  const Timed made = run_with_deadline(
      {"campaign", "run", (base / "small.toml").string(), "--db", (base / "small.db").string()});
  ASSERT_EQ(made.status, 0) << made.err;

  std::vector<BadInput> inputs;
  for (auto part : {campaign_file_inputs(), campaign_command_inputs(), reader_inputs(),
                    export_inputs(), trial_inputs(), other_inputs()})
    inputs.insert(inputs.end(), part.begin(), part.end());
  int failed = 0;
  double slowest = 0.0;
  for (const BadInput& input : inputs) {
    TempDir dir;
    std::filesystem::copy_file(base / "small.db", dir / "small.db");
    std::filesystem::copy_file(base / "small.toml", dir / "small.toml");
    for (const auto& [name, content] : input.files)
      ASSERT_NO_FATAL_FAILURE(make_file(dir / name, content));
    std::vector<std::string> args;
    for (const std::string& a : input.args)
      args.push_back(expand(a, dir.path()));
    const std::string command =
        fmt::format("graspctl {}", fmt::join(input.args, " ")).substr(0, 160);
    const auto before = folder_files(dir.path());
    const Timed t = run_with_deadline(args, 20.0);
    slowest = std::max(slowest, t.seconds);
    std::vector<std::string> problems;
    if (t.status != 2) problems.push_back(fmt::format("exit status {}", t.status));
    for (const std::string& needle : input.needles)
      if (t.err.find(expand(needle, dir.path())) == std::string::npos)
        problems.push_back(fmt::format("no '{}' in the message", needle));
    if (t.err.find("internal error") != std::string::npos) problems.emplace_back("internal error");
    if (folder_files(dir.path()) != before) problems.emplace_back("a file changed or was left");
    if (!problems.empty()) {
      ++failed;
      ADD_FAILURE() << command << ": " << fmt::format("{}", fmt::join(problems, "; ")) << "\n  "
                    << t.err.substr(0, 600);
    }
  }
  // the figures go to the test report (--gtest_output=xml), not to the console
  RecordProperty("bad_inputs", static_cast<int>(inputs.size()));
  RecordProperty("not_refused_cleanly", failed);
  RecordProperty("slowest_seconds", fmt::format("{:.2f}", slowest));
  EXPECT_GE(inputs.size(), 100U);
}

}  // namespace
}  // namespace graspctl::test
