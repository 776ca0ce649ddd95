#include "progress_bar.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace wgclient {

std::string progress_bar(double fraction, int width) {
  if (!std::isfinite(fraction)) fraction = 0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::floor(fraction * width + 1e-9));
  std::string bar = "[";
  bar.append(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  bar += ']';
  return bar;
}

void LiveBlock::clear() {
  if (drawn_ > 0) out_ << "\x1b[" << drawn_ << "F\x1b[J";  // to the start of the first line, clear below
  drawn_ = 0;
  out_.flush();
}

void LiveBlock::draw(const std::vector<std::string>& lines) {
  std::string text;
  if (drawn_ > 0) text += "\x1b[" + std::to_string(drawn_) + "F";
  for (const auto& l : lines) text += "\x1b[2K" + l + "\n";
  text += "\x1b[J";
  out_ << text;
  out_.flush();
  drawn_ = lines.size();
}

void LiveBlock::draw(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  draw(lines);
}

}  // namespace wgclient
