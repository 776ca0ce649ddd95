#include "wait_report.h"

#include "exit_codes.h"
#include "status_view.h"
#include "watch.h"

namespace wgclient {

int wait_and_report(const Context& ctx, const std::vector<std::string>& ids) {
  const View view = [](const std::vector<Status>& all, int width) {
    std::string text;
    for (const auto& s : all) text += progress_line(s, width) + "\n";
    return text;
  };
  const auto final = watch(ctx, ids, view, {});
  bool ok = true;
  nlohmann::json docs = nlohmann::json::array();
  for (const auto& s : final) {
    ok = ok && s.ok();
    docs.push_back(s.record);
    if (s.ok()) ctx.info(final_line(s));
    else ctx.err << "wgclient: " << final_line(s) << "\n";
  }
  if (ctx.options.json) ctx.print_json(docs.size() == 1 ? docs[0] : docs);
  return ok ? kExitOk : kExitFailed;
}

}  // namespace wgclient
