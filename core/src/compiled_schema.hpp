#pragma once
// A JSON Schema parsed once and used for many documents, and the cache that keeps them. Private to
// core: Params::resolve keeps one per parameter table (valijson's parse of a schema costs tens of
// microseconds, paid on every fit before) and validate_against_schema one per schema content.
// valijson stays in the .cpp.
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/json_schema.hpp"

namespace valijson {
class Schema;
}

namespace inklearn {

class CompiledSchema {
 public:
  /// \throws ConfigError "invalid JSON Schema: ..." when `schema` is not a draft-7 schema.
  explicit CompiledSchema(const nlohmann::json& schema);
  ~CompiledSchema();
  CompiledSchema(const CompiledSchema&) = delete;
  CompiledSchema& operator=(const CompiledSchema&) = delete;

  /// The violations of `document`, as validate_against_schema lists them. Safe to call from
  /// several threads at once (the parsed schema is only read).
  std::vector<SchemaViolation> validate(const nlohmann::json& document) const;

 private:
  std::unique_ptr<valijson::Schema> schema_;
  nlohmann::json source_;  ///< the schema's JSON, for the allowed values of a failed enum
};

/// A process-wide map from a key to an immutable value made on its first use, shared by every
/// thread. Bounded: full, it starts again empty (values in use live on through their shared_ptr).
template <class Key, class Value>
class SharedCache {
 public:
  explicit SharedCache(std::size_t bound) : bound_(bound) {}

  /// The value of `key`, made by `make()` (a shared_ptr<const Value>) when there is none yet;
  /// `make` runs outside the lock and may throw, leaving the cache as it was.
  template <class Make>
  std::shared_ptr<const Value> get(const Key& key, Make&& make) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (const auto it = map_.find(key); it != map_.end()) return it->second;
    }
    std::shared_ptr<const Value> made = make();
    const std::lock_guard<std::mutex> lock(mutex_);
    if (map_.size() >= bound_) map_.clear();
    return map_.try_emplace(key, std::move(made)).first->second;
  }

 private:
  std::size_t bound_;
  std::mutex mutex_;
  std::unordered_map<Key, std::shared_ptr<const Value>> map_;
};

/// Throws ConfigError "<what> is invalid:" with one line per violation (as require_valid does).
void throw_if_invalid(const std::vector<SchemaViolation>& violations, const std::string& what,
                      const std::string& pointer_prefix);

}  // namespace inklearn
