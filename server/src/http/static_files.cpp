#include "http/static_files.h"

#include <fstream>
#include <sstream>

#include "http/problem.h"

#ifndef WETGRAN_SOURCE_WEB_DIR
#define WETGRAN_SOURCE_WEB_DIR ""
#endif
#ifndef WETGRAN_INSTALL_WEB_DIR
#define WETGRAN_INSTALL_WEB_DIR ""
#endif

namespace wetgran::server {

namespace fs = std::filesystem;

StaticFiles::StaticFiles(const fs::path& root) {
  std::error_code ec;
  if (root.empty() || !fs::is_directory(root, ec)) return;
  root_ = fs::canonical(root, ec);
  if (ec) root_.clear();
}

std::string StaticFiles::mime_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".gif") return "image/gif";
  if (ext == ".ico") return "image/vnd.microsoft.icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".woff") return "font/woff";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

HttpResponse StaticFiles::serve(const std::vector<std::string>& segments) const {
  auto missing = [&] { return not_found("no such file", "path", "files of the web page"); };
  if (!enabled()) throw not_found("no web page is installed (see --web-root)", "path", "/v1/... API paths");
  fs::path p = root_;
  for (const auto& s : segments) {
    if (s.empty() || s == "." || s == ".." || s.find('\\') != std::string::npos ||
        s.find('\0') != std::string::npos || s.find('/') != std::string::npos)
      throw missing();
    p /= s;
  }
  std::error_code ec;
  if (fs::is_directory(p, ec)) p /= "index.html";
  const fs::path real = fs::canonical(p, ec);
  if (ec) throw missing();
  // Must stay inside the root (a symlink may point elsewhere).
  auto rel = real.lexically_relative(root_);
  if (rel.empty() || *rel.begin() == "..") throw missing();
  if (!fs::is_regular_file(real, ec)) throw missing();
  std::ifstream in(real, std::ios::binary);
  if (!in) throw missing();
  std::ostringstream ss;
  ss << in.rdbuf();
  HttpResponse r;
  r.content_type = mime_type(real);
  r.body = ss.str();
  r.set("Cache-Control", "no-cache");
  return r;
}

fs::path default_web_root(const fs::path& executable) {
  std::error_code ec;
  const fs::path exe = fs::canonical(executable, ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "wetgran" / "web";
    if (fs::is_directory(installed, ec)) return installed;
  }
  const fs::path configured_install = WETGRAN_INSTALL_WEB_DIR;
  if (!configured_install.empty() && fs::is_directory(configured_install, ec)) return configured_install;
  return fs::path(WETGRAN_SOURCE_WEB_DIR);
}

}  // namespace wetgran::server
