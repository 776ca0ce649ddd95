// A plain-text table (wgsim and wgclient): a header row, columns padded to their widest cell, numbers
// right-aligned.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace wetgran::report {

class Table {
 public:
  enum class Align { Left, Right };
  struct Column {
    std::string header;
    Align align = Align::Left;
  };

  explicit Table(std::vector<Column> columns) : columns_(std::move(columns)) {}
  // Missing trailing cells are left blank; extra cells are an error (std::invalid_argument).
  void add_row(std::vector<std::string> cells);
  std::size_t rows() const { return rows_.size(); }
  // Widths count UTF-8 code points, so "±" and the progress bar's blocks line up.
  void print(std::ostream& out) const;
  std::string str() const;

 private:
  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// Display width of UTF-8 text (code points; no wide characters are used here).
std::size_t display_width(const std::string& s);

}  // namespace wetgran::report
