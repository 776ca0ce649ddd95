// Static files for the web page, from one root directory, with no way out of it: ".." segments,
// backslashes and NUL bytes are refused, and the resolved path (symlinks followed) must stay under the
// canonical root.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "http/http_message.h"

namespace wetgran::server {

class StaticFiles {
 public:
  // An empty or missing root serves nothing (every path is 404).
  explicit StaticFiles(const std::filesystem::path& root);
  const std::filesystem::path& root() const { return root_; }
  bool enabled() const { return !root_.empty(); }

  // The file for these decoded path segments (a directory serves its index.html). Throws ApiError 404.
  HttpResponse serve(const std::vector<std::string>& segments) const;

  static std::string mime_type(const std::filesystem::path& p);

 private:
  std::filesystem::path root_;  // canonical, or empty
};

// The default web root: next to an installed binary (../share/wetgran/web), else the source tree's web/.
std::filesystem::path default_web_root(const std::filesystem::path& executable);

}  // namespace wetgran::server
