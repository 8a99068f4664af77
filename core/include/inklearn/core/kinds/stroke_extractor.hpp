#pragma once
/// \file kinds/stroke_extractor.hpp
/// Slot "stroke-extractor": turns a character image (and optional stroke data) into ordered,
/// directed strokes with their ink samples.
#include <string>

#include <nlohmann/json.hpp>

#include "inklearn/core/plugin.hpp"
#include "inklearn/core/progress.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// The input of an extraction: the image and, where the extractor uses it, stroke data
/// (e.g. a hanzi-writer-data document: outlines + medians).
struct StrokeInput {
  GrayImage image;
  nlohmann::json stroke_data;  ///< null when there is none
  std::string source;          ///< file name(s) for error messages
};

class INKLEARN_CORE_EXPORT StrokeExtractor : public Plugin {
 public:
  ~StrokeExtractor() override;
  PluginKind kind() const final { return PluginKind::kStrokeExtractor; }
  /// Checks the image (non-empty, pixel count = width*height) then calls the plugin; checks that
  /// every returned stroke has samples and a median of >= 2 points, all finite.
  StrokeSet extract(const StrokeInput& input, const RunContext& ctx);

 protected:
  virtual StrokeSet do_extract(const StrokeInput& input, const RunContext& ctx) = 0;
};

}  // namespace inklearn
