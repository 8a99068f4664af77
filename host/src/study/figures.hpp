#pragma once
// The figures of a study (docs/studies.md), written into DIR/figures/: box_<metric>.png (the
// distribution of each metric per variant, drawn with the host plot module) and grid.png
// (demonstration and each variant's result for the chosen items) and, for the character
// pipeline, panel.png (the paper's Fig. 5: demonstration, strokes, components, results).
#include <filesystem>

#include "study/plan.hpp"
#include "study/summary.hpp"

namespace inklearn::host::study {

/// Writes the figures the study asks for. \throws DataError when a file cannot be written.
void write_figures(const Plan& plan, const Results& results, const std::filesystem::path& out_dir);

}  // namespace inklearn::host::study
