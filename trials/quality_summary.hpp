#pragma once
//! The grasp-quality part of a summary (docs/quality.md): per setting and strategy the
//! Ferrari-Canny epsilon's median and quartiles over the grasps held, the disturbance test's pass
//! rate and, for pull6, the held force per direction; and the paired comparison of the two
//! strategies on the pairs that both held: the sign test of epsilon, McNemar of the passes.

#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "storage/trial_store.hpp"

namespace graspctl {

//! The median and quartiles of some values: linear interpolation between the order statistics
//! (quantile p at position p (n - 1) of the sorted values); NaN when there are none.
struct Quartiles {
  int n = 0;
  double q1 = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
  double q3 = std::numeric_limits<double>::quiet_NaN();
};
//! The quartiles of the finite values (NaN ones are left out).
Quartiles quartiles(std::vector<double> values);

//! One strategy's quality in one setting.
struct StrategyQuality {
  Quartiles epsilon;        //!< of the successes that measured it
  std::string disturbance;  //!< the test its trials ran: "pull6", "bump", "manual"; empty: none
  int tested = 0;           //!< successes with a result of the test
  int passed = 0;           //!< of them, those that passed
  std::array<Quartiles, 6> pull_held_n;  //!< pull6: per direction (+x, -x, ...) [N]
};

//! Paired comparison over the pairs of trials (same offset and repetition) that both held.
struct QualityComparison {
  int pairs = 0;                //!< both held and measured epsilon
  int adaptive_higher = 0;      //!< of them, the adaptive grasp's epsilon was higher
  int non_adaptive_higher = 0;  //!< the non-adaptive one's (the rest are ties)
  //! the two-sided exact sign test of adaptive_higher against non_adaptive_higher
  double sign_p() const;
  //! both tested by the disturbance: both passed, only one, neither
  int tested = 0;
  int both_passed = 0;
  int adaptive_only = 0;
  int non_adaptive_only = 0;
  //! the exact McNemar test of the discordant pairs
  double mcnemar_p() const;
  //! pull6, per direction (+x, -x, ...): the pairs that both held and were both pulled that way,
  //! and in how many the adaptive grasp held the greater force, or the non-adaptive one
  std::array<int, 6> pull_pairs{};
  std::array<int, 6> pull_adaptive_higher{};
  std::array<int, 6> pull_non_adaptive_higher{};
  //! the exact sign test of one direction's held forces
  double pull_sign_p(std::size_t direction) const;
};

//! The quality of one setting, both strategies.
struct SettingQuality {
  StrategyQuality adaptive, non_adaptive;
  QualityComparison paired;
  //! whether any trial measured a quality or ran a disturbance test (none on a real hand
  //! without a manual bump or pull)
  bool measured() const noexcept;
};

//! The quality of the records of one setting.
SettingQuality setting_quality(const std::vector<QualityRecord>& records,
                               const GraspSetting& setting);

//! The summary's lines of a setting's quality, each starting with two spaces; name is the
//! setting as the summary names it.
std::string quality_text(const SettingQuality& q, const std::string& name);
//! The same as JSON.
nlohmann::json quality_json(const SettingQuality& q);

}  // namespace graspctl
