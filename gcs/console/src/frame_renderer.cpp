#include "skytrack/gcs/console/frame_renderer.hpp"

#include <chafa.h>

#include <algorithm>
#include <charconv>

namespace skytrack::gcs {

struct FrameRenderer::Impl {
  CellColours colours;
  bool unicode;
  ChafaSymbolMap* symbols = nullptr;
  int last_cols = 0, last_rows = 0, last_w = 1, last_h = 1;
};

FrameRenderer::FrameRenderer(CellColours colours, bool unicode) : impl_{std::make_unique<Impl>()} {
  impl_->colours = colours;
  impl_->unicode = unicode;
  impl_->symbols = chafa_symbol_map_new();
  if (unicode) {
    chafa_symbol_map_add_by_tags(impl_->symbols,
                                 static_cast<ChafaSymbolTags>(CHAFA_SYMBOL_TAG_BLOCK | CHAFA_SYMBOL_TAG_BORDER |
                                                              CHAFA_SYMBOL_TAG_SPACE | CHAFA_SYMBOL_TAG_STIPPLE));
  } else {
    chafa_symbol_map_add_by_tags(impl_->symbols, CHAFA_SYMBOL_TAG_ASCII);
  }
}

FrameRenderer::~FrameRenderer() {
  if (impl_->symbols != nullptr) chafa_symbol_map_unref(impl_->symbols);
}

CellGrid FrameRenderer::render(const cv::Mat& bgr, int max_cols, int max_rows) {
  CellGrid grid;
  if (bgr.empty() || bgr.type() != CV_8UC3 || max_cols < 2 || max_rows < 2) return grid;
  gint cols = max_cols, rows = max_rows;
  chafa_calc_canvas_geometry(bgr.cols, bgr.rows, &cols, &rows, 0.5f, TRUE, FALSE);
  cols = std::clamp(cols, 1, max_cols);
  rows = std::clamp(rows, 1, max_rows);

  ChafaCanvasConfig* config = chafa_canvas_config_new();
  chafa_canvas_config_set_geometry(config, cols, rows);
  chafa_canvas_config_set_symbol_map(config, impl_->symbols);
  switch (impl_->colours) {
    case CellColours::indexed16: chafa_canvas_config_set_canvas_mode(config, CHAFA_CANVAS_MODE_INDEXED_16); break;
    case CellColours::indexed8: chafa_canvas_config_set_canvas_mode(config, CHAFA_CANVAS_MODE_INDEXED_8); break;
    case CellColours::none: chafa_canvas_config_set_canvas_mode(config, CHAFA_CANVAS_MODE_FGBG); break;
  }
  ChafaCanvas* canvas = chafa_canvas_new(config);
  const cv::Mat src = bgr.isContinuous() ? bgr : bgr.clone();
  chafa_canvas_draw_all_pixels(canvas, CHAFA_PIXEL_BGR8, src.data, src.cols, src.rows, static_cast<gint>(src.step[0]));
  grid.cols = cols;
  grid.rows = rows;
  grid.cells.resize(static_cast<std::size_t>(cols * rows));
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      Cell& c = grid.cells[static_cast<std::size_t>(y * cols + x)];
      c.ch = chafa_canvas_get_char_at(canvas, x, y);
      gint fg = 7, bg = 0;
      chafa_canvas_get_raw_colors_at(canvas, x, y, &fg, &bg);  // palette indices (get_colors_at gives RGB)
      c.fg = impl_->colours == CellColours::none ? -1 : fg;
      c.bg = impl_->colours == CellColours::none ? -1 : bg;
    }
  }
  chafa_canvas_unref(canvas);
  chafa_canvas_config_unref(config);
  impl_->last_cols = cols;
  impl_->last_rows = rows;
  impl_->last_w = bgr.cols;
  impl_->last_h = bgr.rows;
  return grid;
}

SixelImage FrameRenderer::render_sixel(const cv::Mat& bgr, int max_cols, int max_rows, CellPixels cell) {
  SixelImage out;
  if (bgr.empty() || bgr.type() != CV_8UC3 || max_cols < 1 || max_rows < 1 || cell.width < 1 || cell.height < 1) {
    return out;
  }
  gint cols = max_cols, rows = max_rows;
  chafa_calc_canvas_geometry(bgr.cols, bgr.rows, &cols, &rows,
                             static_cast<gfloat>(cell.width) / static_cast<gfloat>(cell.height), TRUE, FALSE);
  cols = std::clamp(cols, 1, max_cols);
  rows = std::clamp(rows, 1, max_rows);

  ChafaCanvasConfig* config = chafa_canvas_config_new();
  chafa_canvas_config_set_geometry(config, cols, rows);
  chafa_canvas_config_set_cell_geometry(config, cell.width, cell.height);
  chafa_canvas_config_set_pixel_mode(config, CHAFA_PIXEL_MODE_SIXELS);
  chafa_canvas_config_set_canvas_mode(config, CHAFA_CANVAS_MODE_TRUECOLOR);
  ChafaCanvas* canvas = chafa_canvas_new(config);
  const cv::Mat src = bgr.isContinuous() ? bgr : bgr.clone();
  chafa_canvas_draw_all_pixels(canvas, CHAFA_PIXEL_BGR8, src.data, src.cols, src.rows, static_cast<gint>(src.step[0]));
  // The sixel introducer and terminator come from libchafa's fallback terminal description (the DEC
  // sequences every sixel terminal understands), not from the detected one, which may lack them when
  // sixels were forced.
  ChafaTermInfo* seqs = chafa_term_db_get_fallback_info(chafa_term_db_get_default());
  GString* printed = chafa_canvas_print(canvas, seqs);
  out.data.assign(printed->str, printed->len);
  g_string_free(printed, TRUE);
  chafa_term_info_unref(seqs);
  chafa_canvas_unref(canvas);
  chafa_canvas_config_unref(config);
  out.cols = cols;
  out.rows = rows;
  // The size as the image says it (raster attributes "Pan;Pad;W;H): libchafa makes the height a whole
  // number of six-pixel bands, so it may stop up to 5 px short of rows x cell height, never beyond.
  if (const auto q = out.data.find("q\""); q != std::string::npos) {
    int v[4] = {0, 0, 0, 0};
    const char* p = out.data.data() + q + 2;
    const char* const end = out.data.data() + out.data.size();
    for (int& x : v) {
      p = std::from_chars(p, end, x).ptr;
      if (p < end && *p == ';') ++p;
    }
    out.width_px = v[2];
    out.height_px = v[3];
  }
  impl_->last_cols = cols;
  impl_->last_rows = rows;
  impl_->last_w = bgr.cols;
  impl_->last_h = bgr.rows;
  return out;
}

std::pair<int, int> FrameRenderer::cell_of(int x, int y) const {
  return {x * impl_->last_cols / std::max(1, impl_->last_w), y * impl_->last_rows / std::max(1, impl_->last_h)};
}

}  // namespace skytrack::gcs
