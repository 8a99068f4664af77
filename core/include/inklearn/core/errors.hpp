#pragma once
/// \file errors.hpp
/// The typed error hierarchy of inklearn. Every error that crosses a plugin boundary is one of
/// these core-owned types (their vtables live in libinklearn_core, so they stay valid when a
/// plugin library is unloaded). Messages name the thing at fault and, where possible, what to do.
#include <stdexcept>
#include <string>

#include "inklearn/core/export.hpp"

namespace inklearn {

/// Base of all inklearn errors. `what()` is a complete, user-facing sentence.
class INKLEARN_CORE_EXPORT Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
};

/// A configuration, parameter or command-line value is invalid. The message starts with the
/// JSON pointer of the offending value where there is one (e.g. `/mixture/params/tol`).
class INKLEARN_CORE_EXPORT ConfigError : public Error {
 public:
  using Error::Error;
  ~ConfigError() override;
};

/// A plugin library could not be found, loaded, matched to the host ABI or instantiated.
class INKLEARN_CORE_EXPORT PluginLoadError : public Error {
 public:
  using Error::Error;
  ~PluginLoadError() override;
};

/// Input data is missing, malformed or degenerate (a missing file, NaN, too few samples, ...).
class INKLEARN_CORE_EXPORT DataError : public Error {
 public:
  using Error::Error;
  ~DataError() override;
};

/// An algorithm could not produce a valid result from valid input (e.g. a singular model).
class INKLEARN_CORE_EXPORT AlgorithmError : public Error {
 public:
  using Error::Error;
  ~AlgorithmError() override;
};

}  // namespace inklearn
