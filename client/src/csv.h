// CSV as RFC 4180 writes it: fields with a comma, a quote or a line break are quoted, quotes doubled;
// rows end in "\n" (which every CSV reader accepts).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace wgclient {

std::string csv_field(const std::string& text);
void write_csv_row(std::ostream& out, const std::vector<std::string>& fields);

}  // namespace wgclient
