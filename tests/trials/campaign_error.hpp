#pragma once
// The message of the ConfigError that parsing a campaign's text gives, for the campaign tests.

#include <string>

#include "controller/errors.hpp"
#include "trials/campaign.hpp"

namespace graspctl::test {

inline std::string campaign_error(const std::string& text) {
  try {
    Campaign::from_toml(text, "c.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace graspctl::test
