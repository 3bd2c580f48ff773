#include "controller/closing_rest.hpp"

namespace graspctl {

bool ClosingRest::update(const HandState& measured, const Diagnostics& diagnostics,
                         double since_close, double dt) noexcept {
  if (!(params_.duration > 0.0)) return false;
  bool still = diagnostics.undecided == 0;
  for (int k = 0; k < plan_.form_size && still; ++k) {
    const int f = plan_.form[static_cast<std::size_t>(k)];
    still = measured.dq.col(f).cwiseAbs().maxCoeff() < params_.speed;
  }
  still_for_ = still ? still_for_ + dt : 0.0;
  return since_close >= params_.earliest - 1e-9 && still_for_ >= params_.duration - 1e-9;
}

}  // namespace graspctl
