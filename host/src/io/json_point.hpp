#pragma once
/// \file json_point.hpp
/// How the results files write a 2-D point: the JSON array [x, y].
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace inklearn::host {

inline nlohmann::json json_point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace inklearn::host
