// Progress bars: the bar itself (pure text, testable), and a redrawable block of lines on a terminal.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace wgclient {

// "[#########...........]" with `width` cells inside the brackets, fraction clamped to [0, 1].
std::string progress_bar(double fraction, int width = 20);

// A block of lines redrawn in place (cursor up + clear), for --wait and status --watch. Only used when
// stdout is a terminal; on anything else the caller prints final results instead.
class LiveBlock {
 public:
  explicit LiveBlock(std::ostream& out) : out_(out) {}
  ~LiveBlock() { finish(); }
  LiveBlock(const LiveBlock&) = delete;
  LiveBlock& operator=(const LiveBlock&) = delete;

  void draw(const std::vector<std::string>& lines);
  void draw(const std::string& text);  // text with '\n'-separated lines
  // Erases the block (so the final report replaces it).
  void clear();
  // Leaves the block as it is and ends the redrawing.
  void finish() { drawn_ = 0; }

 private:
  std::ostream& out_;
  std::size_t drawn_ = 0;
};

}  // namespace wgclient
