#pragma once
// Typed exceptions thrown at the boundaries (readers, configuration, constructors).
// Expected run-time outcomes (too few matches, a rejected update, a reset) are values in
// the step diagnostics, never exceptions.

#include <stdexcept>
#include <string>
#include <string_view>

namespace ekfslam {

/// Base of every exception ekfslam throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A dataset, trajectory or image that cannot be read or is malformed.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A configuration key or value that does not exist or is out of range.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// Throws ConfigError "FIELD = VALUE: must be RULE" unless `ok`: the one form every
/// config struct's validation uses.
inline void require_config(bool ok, std::string_view field, std::string_view rule, double value) {
  if (!ok) {
    throw ConfigError(std::string(field) + " = " + std::to_string(value) + ": must be " +
                      std::string(rule));
  }
}

/// `config` after validate(config) (found by argument-dependent lookup) has accepted it, for
/// a constructor's member initializer list: the configuration is checked before any member is
/// built from it.
template <class Config>
const Config& validated(const Config& config) {
  validate(config);
  return config;
}

}  // namespace ekfslam
