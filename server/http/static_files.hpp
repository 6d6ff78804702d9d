// Mapping a request path onto a file under the web root, refusing anything that escapes it.
#pragma once

#include <filesystem>
#include <string_view>

namespace corniche::http {

/// Outcome of resolving a request path.
enum class StaticStatus {
  Ok,        ///< `file` is a regular file inside the root
  NotFound,  ///< a well-formed path naming nothing servable (404)
  Refused,   ///< ".." segments, backslashes, NUL, or a symlink leading outside the root (403)
};

/// Resolves a URL-decoded request path such as "/js/app.js" ("/" means "/index.html").
struct StaticLookup {
  StaticStatus status = StaticStatus::NotFound;
  std::filesystem::path file;  ///< set when status == Ok
};

/// Looks `request_path` up under `root` (must be canonical, e.g. from canonical()).
StaticLookup resolve_static(const std::filesystem::path& root, std::string_view request_path);

/// The MIME type served for a file name's extension ("application/octet-stream" otherwise).
const char* mime_type(const std::filesystem::path& file);

}  // namespace corniche::http
