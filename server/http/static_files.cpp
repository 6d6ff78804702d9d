#include "server/http/static_files.hpp"

#include <algorithm>
#include <string>
#include <system_error>

namespace corniche::http {

StaticLookup resolve_static(const std::filesystem::path& root, std::string_view request_path) {
  namespace fs = std::filesystem;
  StaticLookup out;
  if (request_path.empty() || request_path.front() != '/') return {StaticStatus::Refused, {}};
  // Refuse before touching the file system: any ".." segment, "\" or NUL is an escape attempt.
  std::size_t start = 1;
  while (start <= request_path.size()) {
    const std::size_t end = std::min(request_path.find('/', start), request_path.size());
    if (request_path.substr(start, end - start) == "..") return {StaticStatus::Refused, {}};
    start = end + 1;
  }
  if (request_path.find('\\') != std::string_view::npos ||
      request_path.find('\0') != std::string_view::npos)
    return {StaticStatus::Refused, {}};

  std::string rel(request_path.substr(1));
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  std::error_code ec;
  const fs::path candidate = fs::weakly_canonical(root / rel, ec);
  if (ec) return out;
  // A symlink inside web/ must not lead outside it either.
  const auto [root_end, unused] =
      std::mismatch(root.begin(), root.end(), candidate.begin(), candidate.end());
  (void)unused;
  if (root_end != root.end()) return {StaticStatus::Refused, {}};
  if (!fs::is_regular_file(candidate, ec)) return out;
  return {StaticStatus::Ok, candidate};
}

const char* mime_type(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".md" || ext == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace corniche::http
