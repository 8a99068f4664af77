#include "inklearn/core/errors.hpp"

#include "inklearn/core/progress.hpp"

namespace inklearn {

Error::Error(const std::string& message) : std::runtime_error(message) {}
Error::~Error() = default;
ConfigError::~ConfigError() = default;
PluginLoadError::~PluginLoadError() = default;
DataError::~DataError() = default;
AlgorithmError::~AlgorithmError() = default;
ProgressSink::~ProgressSink() = default;

}  // namespace inklearn
