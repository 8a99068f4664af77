#pragma once
/// \file version.hpp
/// The host's version and the source revision it was built from (recorded in every result).

namespace inklearn::host {

/// The project version of this build (CMake's PROJECT_VERSION, e.g. "0.1.0").
const char* version();
/// The git revision of the source tree at build time: "<sha>", "<sha>-dirty" (uncommitted
/// changes to tracked files) or "" when the tree was not a git checkout.
const char* git_revision();

}  // namespace inklearn::host
