#include "error_report.h"

#include "server_url.h"
#include "wetgran/cli/parameter_options.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"

namespace wgclient {
namespace {

std::string text(const nlohmann::json& p, const char* key) {
  auto it = p.find(key);
  return it != p.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

std::string start_command(const std::string& url) {
  std::string listen = "127.0.0.1:8080";
  try {
    const ServerUrl u = parse_server_url(url);
    listen = u.authority();
    if (u.port == "80") listen += ":80";
  } catch (const std::exception&) {
  }
  return "wgserverd --db wetgran.db --listen " + listen;
}

void print_server_error(std::ostream& err, const ServerError& e) {
  const auto& p = e.problem();
  std::string title = text(p, "title");
  err << "wgclient: the server answered " << e.status() << (title.empty() ? "" : " " + title);
  const std::string detail = text(p, "detail");
  err << (detail.empty() ? "" : ": " + detail) << "\n";
  if (const auto f = text(p, "field"); !f.empty()) {
    // A run parameter or analysis option (phi, or phi[1] of a sweep's list): the option that sets it.
    const std::string name = f.substr(0, f.find('['));
    std::string option = wetgran::cli::option_for_field(wetgran::run_parameters(), name);
    const bool run_parameter = !option.empty();
    if (option.empty()) option = wetgran::cli::option_for_field(wetgran::analysis_options(), name);
    // wgclient sends the run parameters the user gave; the daemon fills in the others from the preset or the
    // defaults.
    const std::string note = run_parameter ? wetgran::cli::untyped_value_note(e.request(), name) : "";
    err << "  field:   " << f << (option.empty() ? "" : " (option " + option + ")")
        << (note.empty() ? "" : " (" + note + ")") << "\n";
  }
  if (const auto a = text(p, "allowed"); !a.empty()) err << "  allowed: " << a << "\n";
  if (e.status() == 401) err << "  (give the daemon's token with --token or WETGRAN_TOKEN)\n";
}

void print_unreachable(std::ostream& err, const UnreachableError& e) {
  err << "wgclient: cannot reach the wetgran daemon at " << e.url() << " (" << e.reason() << ").\n";
  if (e.unknown_host()) {
    err << "That host name does not resolve: check --server (or WETGRAN_SERVER); the default is " << kDefaultServer
        << ".\n";
    return;
  }
  err << "The daemon may not be running. Start it with\n"
      << "  " << start_command(e.url()) << " &\n"
      << "or point wgclient at a running one with --server URL (or WETGRAN_SERVER).\n";
}

nlohmann::json server_error_json(const ServerError& e) {
  nlohmann::json j = e.problem();
  j["status"] = e.status();
  return {{"error", "server"}, {"problem", j}};
}

nlohmann::json unreachable_json(const UnreachableError& e) {
  nlohmann::json j = {{"error", "unreachable"}, {"url", e.url()}, {"detail", e.reason()}};
  if (!e.unknown_host()) j["start"] = start_command(e.url());
  return j;
}

}  // namespace wgclient
