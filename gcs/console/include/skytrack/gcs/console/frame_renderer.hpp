#pragma once
// A BGR image for the terminal through libchafa, either as cells — one symbol and an indexed
// foreground/background colour per cell, which the front end puts on screen (ncurses colour pairs);
// chafa picks the symbols (block/border shapes with UTF-8, ASCII otherwise) that best match each cell —
// or as one sixel image that covers whole cells, which the front end writes to the terminal itself.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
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

// The pixel size of one character cell (from TIOCGWINSZ; 10x20 where the terminal does not say).
struct CellPixels {
  int width = 10, height = 20;
  friend bool operator==(const CellPixels&, const CellPixels&) = default;
};

// A sixel image: DCS  ESC P 0;1;0 q  "1;1;W;H  <palette and bands>  ESC \  (libchafa's encoder, at most
// 256 colours) over cols x rows cells: W = cols x cell width, H = rows x cell height rounded down to
// whole six-pixel bands, so it never reaches the cells beyond.
struct SixelImage {
  std::string data;
  int cols = 0, rows = 0;
  int width_px = 0, height_px = 0;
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
  // The same fit, as a sixel image of cells `cell` pixels large. An empty image gives empty data.
  [[nodiscard]] SixelImage render_sixel(const cv::Mat& bgr, int max_cols, int max_rows, CellPixels cell);
  // Cell coordinates of image pixel (x, y) in the last render (for drawing markers on top).
  [[nodiscard]] std::pair<int, int> cell_of(int x, int y) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skytrack::gcs
