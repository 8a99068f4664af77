#pragma once
// Pictures for the report page as data: URIs (PNG), so the page needs no file beside it.
#include <filesystem>
#include <string>

namespace inklearn::host::report {

/// A PNG data: URI of `file` scaled down to fit `size` x `size` pixels (never up), as gray when
/// `gray`; "" when the file is missing or not a readable image (the page then says so).
std::string thumbnail_uri(const std::filesystem::path& file, int size, bool gray);

/// A data: URI of the PNG file as it is; "" when it cannot be read.
std::string png_file_uri(const std::filesystem::path& file);

/// Base64 (RFC 4648, with padding).
std::string base64(const unsigned char* data, std::size_t size);

}  // namespace inklearn::host::report
