#include "wetgran/cli/unknown_arguments.h"

#include <cstdlib>

#include "wetgran/support/edit_distance.h"

namespace wetgran::cli {
namespace {

bool is_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

bool is_option_like(const std::string& s) { return s.size() > 1 && s[0] == '-' && s != "--" && !is_number(s); }

// The app and the subcommands parsed under it, outermost first.
std::vector<const CLI::App*> parsed_chain(const CLI::App& app) {
  std::vector<const CLI::App*> chain = {&app};
  for (;;) {
    const auto subs = chain.back()->get_subcommands();
    if (subs.empty()) return chain;
    chain.push_back(subs.front());
  }
}

// "--name" and "-n" of every option the innermost command accepts: its own, and its parents' while it
// falls through to them.
std::vector<std::string> option_names(const std::vector<const CLI::App*>& chain) {
  std::vector<std::string> names;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    for (const CLI::Option* o : (*it)->get_options()) {
      for (const auto& l : o->get_lnames()) names.push_back("--" + l);
      for (const auto& s : o->get_snames()) names.push_back("-" + s);
    }
    if (!(*it)->get_fallthrough()) break;
  }
  return names;
}

std::vector<std::string> command_names(const CLI::App& app, const std::vector<std::string>& extra) {
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); }))
    names.push_back(s->get_name());
  names.insert(names.end(), extra.begin(), extra.end());
  return names;
}

std::string help_hint(const std::string& program, const std::vector<const CLI::App*>& chain) {
  std::string command = program;
  for (std::size_t i = 1; i < chain.size(); ++i) command += " " + chain[i]->get_name();
  return "see " + command + " --help";
}

}  // namespace

std::optional<std::string> unknown_argument(const CLI::App& app, const std::string& program,
                                            const std::vector<std::string>& extra_commands) {
  const std::vector<std::string> left = app.remaining(true);
  if (left.empty()) return std::nullopt;
  const auto chain = parsed_chain(app);
  const std::string hint = help_hint(program, chain);

  // No command was recognised: the first word is the misspelt command.
  const std::vector<std::string> commands = command_names(app, extra_commands);
  if (chain.size() == 1 && !commands.empty()) {
    for (const auto& word : left) {
      if (is_option_like(word)) continue;
      if (auto unknown = unknown_name("command", word, commands)) return *unknown;
      if (!app.get_subcommands({}).empty()) {
        std::string list;
        for (const auto& c : commands) list += (list.empty() ? "" : ", ") + c;
        return "unknown command " + word + " (commands: " + list + ")";
      }
      break;
    }
  }

  for (const auto& word : left) {
    if (!is_option_like(word)) continue;
    const std::string name = word.substr(0, word.find('='));
    if (auto unknown = unknown_name("option", name, option_names(chain))) return *unknown;
    return "unknown option " + name + " (" + hint + ")";
  }
  for (const auto& word : left)
    if (word != "--") return "unexpected argument " + word + " (" + hint + ")";
  return std::nullopt;
}

}  // namespace wetgran::cli
