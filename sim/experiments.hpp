#pragma once
//! The paper's two controller experiments, reproduced on the simulated hand without an object:
//! Fig. 3 (three fingers; the thumb is pushed by an external force, the contact detector fires,
//! the thumb goes compliant and the springs draw the other two fingers to the 0.05 m rest length)
//! and Fig. 4 (two adjacent fingers pushed together; the collision spring repels only below
//! l_safe = 0.03 m). Each writes a trace CSV of every cycle and returns a short summary.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "sim/trial.hpp"

namespace graspctl::sim {

//! What an experiment measured: named figures (SI units, the names say which) and a text summary.
struct ExperimentSummary {
  std::vector<std::pair<std::string, double>> figures;
  std::string text;                              //!< a few lines for the terminal
  double figure(const std::string& name) const;  //!< throws std::out_of_range if absent
};

//! Fig. 3: form 3, rest length rest_length [m]; the thumb is pushed with push [N] for 0.3 s.
//! Controller parameter overrides (SI) as in TrialSpec::params. Writes the trace to csv (if not
//! empty); throws ConfigError for bad parameters or an unwritable file.
ExperimentSummary run_springs_experiment(const std::filesystem::path& csv,
                                         const std::vector<std::pair<std::string, double>>& params,
                                         double rest_length = 0.05, double push = 1.5);

//! Fig. 4: form 3, non-adaptive strategy at the end of its trajectories; the middle finger is
//! pushed towards the index with a force rising to push [N] over 1 s, held, then released.
ExperimentSummary run_collision_experiment(
    const std::filesystem::path& csv, const std::vector<std::pair<std::string, double>>& params,
    double push = 3.0);

}  // namespace graspctl::sim
