#pragma once
// A BGR image as terminal cells through libchafa: one symbol and an indexed foreground/background
// colour per cell. The front end decides how to put cells on screen (ncurses colour pairs); chafa
// picks the symbols (block/border shapes with UTF-8, ASCII otherwise) that best match each cell.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace skytrack::gcs {

enum class CellColours { none, indexed8, indexed16 };

struct Cell {
  char32_t ch = U' ';
  int fg = 7;  // palette index, -1 = default
  int bg = 0;
};

struct CellGrid {
  int cols = 0, rows = 0;
  std::vector<Cell> cells;  // row-major
  [[nodiscard]] const Cell& at(int x, int y) const { return cells[static_cast<std::size_t>(y * cols + x)]; }
};

class FrameRenderer {
 public:
  FrameRenderer(CellColours colours, bool unicode);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // Fits the image into at most max_cols x max_rows cells keeping its aspect (cells are ~2x taller
  // than wide). An empty image gives an empty grid.
  [[nodiscard]] CellGrid render(const cv::Mat& bgr, int max_cols, int max_rows);
  // Cell coordinates of image pixel (x, y) in the last render (for drawing markers on top).
  [[nodiscard]] std::pair<int, int> cell_of(int x, int y) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skytrack::gcs
