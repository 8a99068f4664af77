#pragma once
// Factories of the built-in pipelines (one per src/pipelines/<name>.cpp), listed in registry.cpp.
#include <memory>

#include "inklearn/host/pipeline.hpp"

namespace inklearn::host {

std::unique_ptr<Pipeline> make_lasa_pipeline();
std::unique_ptr<Pipeline> make_character_pipeline();

}  // namespace inklearn::host
