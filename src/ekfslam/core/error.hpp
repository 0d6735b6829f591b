#pragma once
// Typed exceptions thrown at the boundaries (readers, configuration, constructors).
// Expected run-time outcomes (too few matches, a rejected update, a reset) are values in
// the step diagnostics, never exceptions.

#include <stdexcept>
#include <string>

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

}  // namespace ekfslam
