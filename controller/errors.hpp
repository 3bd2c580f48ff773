#pragma once
//! The exception family of graspctl. Set-up code (loading files, opening databases or CAN
//! interfaces, building controllers) throws one of these; real-time code never throws.

#include <stdexcept>
#include <string>

namespace graspctl {

//! Base of every error graspctl reports to a user. The message is a full sentence that names the
//! file, line or field, what was expected and what was found.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A hand model file or a hand model value is malformed or out of range.
class ModelError : public Error {
 public:
  using Error::Error;
};

//! A signal stopped a long operation (storing a plan) before it ended; what it had begun was
//! rolled back, nothing of it was kept.
class StoppedError : public Error {
 public:
  using Error::Error;
};

//! A configuration value (controller parameter, campaign field, command line value) is invalid.
class ConfigError : public Error {
 public:
  using Error::Error;
};

}  // namespace graspctl
