#pragma once
// Small POSIX helpers of the host (study rows, worker pipes).
#include <string>

namespace inklearn::host {

/// Writes all of `text` to `fd`, retrying short writes and EINTR; false on an error.
bool write_all(int fd, const std::string& text);

}  // namespace inklearn::host
