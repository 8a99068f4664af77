// RFC 7386 JSON merge patch (see study.hpp).
#include "inklearn/host/study.hpp"

namespace inklearn::host::study {

nlohmann::json merge_patch(nlohmann::json target, const nlohmann::json& patch) {
  if (!patch.is_object()) return patch;
  if (!target.is_object()) target = nlohmann::json::object();
  for (const auto& [key, value] : patch.items()) {
    if (value.is_null())
      target.erase(key);
    else
      target[key] = merge_patch(target.contains(key) ? std::move(target[key]) : nlohmann::json(), value);
  }
  return target;
}

}  // namespace inklearn::host::study
