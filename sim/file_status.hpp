#pragma once
// File checks of the loaders, through the error_code overloads of std::filesystem (which never
// throw): a name the file system refuses (a component over 255 bytes, a file used as a folder) is
// a missing file for the user, reported as a ConfigError like any other, not an escaped
// std::filesystem::filesystem_error.
#include <string>
#include <system_error>

namespace rtr::sim {

/// The tail of a "file not found" message: empty when the file simply does not exist, else
/// " (reason)", e.g. " (File name too long)".
inline std::string notFoundReason(const std::error_code& ec) {
  if (!ec || ec == std::errc::no_such_file_or_directory) return "";
  return " (" + ec.message() + ")";
}

}  // namespace rtr::sim
