// FrameRenderer's sixel output, read back by a sixel decoder written from the DEC format (VT330/VT340
// programmer reference, "Sixel Graphics"): the introducer, the raster attributes, colour registers,
// repeats, carriage returns and line feeds, the terminator — and what the pixels show.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <opencv2/imgproc.hpp>

#include "skytrack/gcs/console/frame_renderer.hpp"

namespace skytrack::gcs {
namespace {

struct DecodedSixel {
  std::string error;  // empty when well formed
  int raster_w = 0, raster_h = 0;
  int painted_w = 0, painted_h = 0;  // how far the bands reached
  cv::Mat rgb;                       // raster_w x raster_h, CV_8UC3 in R,G,B order; unpainted stays (1,2,3)
};

DecodedSixel bad(std::string why) {
  DecodedSixel d;
  d.error = std::move(why);
  return d;
}

int number(const std::string& s, std::size_t& i) {
  int v = 0;
  bool any = false;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])) != 0) {
    v = v * 10 + (s[i++] - '0');
    any = true;
  }
  return any ? v : -1;
}

DecodedSixel decode_sixel(const std::string& s) {
  DecodedSixel d;
  if (s.rfind("\x1bP", 0) != 0) return bad("no DCS introducer (ESC P)");
  std::size_t i = 2;
  while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) != 0 || s[i] == ';')) ++i;
  if (i >= s.size() || s[i] != 'q') return bad("no 'q' after the DCS parameters");
  ++i;
  if (i >= s.size() || s[i] != '"') return bad("no raster attributes");
  ++i;
  const int pan = number(s, i);
  if (s[i++] != ';') return bad("bad raster attributes");
  const int pad = number(s, i);
  if (s[i++] != ';') return bad("bad raster attributes");
  d.raster_w = number(s, i);
  if (s[i++] != ';') return bad("bad raster attributes");
  d.raster_h = number(s, i);
  if (pan != 1 || pad != 1 || d.raster_w <= 0 || d.raster_h <= 0) return bad("raster attributes not \"1;1;W;H");
  d.rgb = cv::Mat(d.raster_h, d.raster_w, CV_8UC3, cv::Scalar(1, 2, 3));
  std::map<int, cv::Vec3b> palette;
  cv::Vec3b colour{0, 0, 0};
  int x = 0, y = 0;
  auto paint = [&](char c, int count) {
    const int bits = c - '?';
    for (int k = 0; k < count; ++k, ++x) {
      for (int b = 0; b < 6; ++b) {
        if ((bits & (1 << b)) == 0) continue;
        if (x < d.raster_w && y + b < d.raster_h) d.rgb.at<cv::Vec3b>(y + b, x) = colour;
        d.painted_w = std::max(d.painted_w, x + 1);
        d.painted_h = std::max(d.painted_h, y + b + 1);
      }
    }
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\x1b') {
      if (i + 1 < s.size() && s[i + 1] == '\\' && i + 2 == s.size()) return d;
      d.error = "ESC inside the data, or data after the terminator";
      return d;
    }
    if (c == '#') {
      ++i;
      const int reg = number(s, i);
      if (reg < 0) return bad("colour introducer without a register");
      if (i < s.size() && s[i] == ';') {
        ++i;
        const int space = number(s, i);
        int v[3];
        for (int& p : v) {
          if (s[i++] != ';') return bad("short colour definition");
          p = number(s, i);
        }
        if (space != 2 || v[0] < 0 || v[0] > 100 || v[1] < 0 || v[1] > 100 || v[2] < 0 || v[2] > 100) {
          return bad("colour not RGB in percent");
        }
        palette[reg] = cv::Vec3b(static_cast<uchar>(v[0] * 255 / 100), static_cast<uchar>(v[1] * 255 / 100),
                                 static_cast<uchar>(v[2] * 255 / 100));
      }
      if (!palette.contains(reg)) return bad("colour register used before it is defined");
      colour = palette[reg];
    } else if (c == '!') {
      ++i;
      const int count = number(s, i);
      if (count <= 0 || i >= s.size() || s[i] < '?' || s[i] > '~') return bad("bad repeat");
      paint(s[i++], count);
    } else if (c == '$') {
      x = 0;
      ++i;
    } else if (c == '-') {
      x = 0;
      y += 6;
      ++i;
    } else if (c >= '?' && c <= '~') {
      paint(c, 1);
      ++i;
    } else {
      return bad(std::string{"unexpected byte "} + std::to_string(static_cast<unsigned char>(c)));
    }
  }
  d.error = "no terminator (ESC \\)";
  return d;
}

// Left half red, right half blue, a white square in the middle (BGR).
cv::Mat known_frame() {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(0, 0, 255));
  img(cv::Rect{160, 0, 160, 240}).setTo(cv::Scalar(255, 0, 0));
  cv::rectangle(img, cv::Rect{140, 100, 40, 40}, cv::Scalar(255, 255, 255), cv::FILLED);
  return img;
}

TEST(SixelRendering, AKnownFrameIsAWellFormedSixelOfThePaneSize) {
  FrameRenderer r{CellColours::indexed16, true};
  // The frame pane of a 100x30 terminal (61x21 cells) of 10x20 px cells: 610x420 px; 4:3 fits as 560x420.
  const auto img = r.render_sixel(known_frame(), 61, 21, CellPixels{10, 20});
  EXPECT_EQ(img.cols, 56);
  EXPECT_EQ(img.rows, 21);
  EXPECT_EQ(img.width_px, 560);
  EXPECT_EQ(img.height_px, 420);
  const auto d = decode_sixel(img.data);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.raster_w, 560);
  EXPECT_EQ(d.raster_h, 420);
  EXPECT_EQ(d.painted_w, 560) << "the bands do not reach the raster's width";
  EXPECT_GE(d.painted_h, 420);
  EXPECT_LT(d.painted_h, 420 + 6) << "painted below the raster (onto the cells under the pane)";
  // What it shows: red on the left, blue on the right, white in the middle.
  const auto at = [&](double fx, double fy) {
    return d.rgb.at<cv::Vec3b>(static_cast<int>(fy * d.raster_h), static_cast<int>(fx * d.raster_w));
  };
  const auto red = at(0.2, 0.2), blue = at(0.8, 0.8), white = at(0.5, 0.5);
  EXPECT_GT(red[0], 200);
  EXPECT_LT(red[2], 60);
  EXPECT_GT(blue[2], 200);
  EXPECT_LT(blue[0], 60);
  EXPECT_GT(white[0], 200);
  EXPECT_GT(white[1], 200);
  EXPECT_GT(white[2], 200);
  for (int y = 0; y < d.raster_h; y += 7) {
    for (int x = 0; x < d.raster_w; x += 7) {
      ASSERT_NE(d.rgb.at<cv::Vec3b>(y, x), cv::Vec3b(1, 2, 3)) << "pixel " << x << "," << y << " not painted";
    }
  }
}

TEST(SixelRendering, TheCellSizeComesFromTheTerminal) {
  FrameRenderer r{CellColours::indexed16, true};
  const auto img = r.render_sixel(known_frame(), 61, 21, CellPixels{6, 13});  // xterm's default font
  const auto d = decode_sixel(img.data);
  ASSERT_TRUE(d.error.empty()) << d.error;
  EXPECT_EQ(d.raster_w, img.cols * 6);
  EXPECT_EQ(d.raster_h, img.rows * 13 / 6 * 6) << "whole six-pixel bands, within the cells";
  EXPECT_EQ(img.width_px, d.raster_w);
  EXPECT_EQ(img.height_px, d.raster_h);
  EXPECT_LE(d.painted_h, img.rows * 13) << "painted onto the cells under the image";
  EXPECT_LE(img.cols, 61);
  EXPECT_LE(img.rows, 21);
  // Still 4:3 within a cell.
  EXPECT_NEAR(static_cast<double>(d.raster_w) / d.raster_h, 4.0 / 3.0, 6.0 / d.raster_h + 0.05);
}

TEST(SixelRendering, MarkersLandWhereTheImageIs) {
  FrameRenderer r{CellColours::indexed16, true};
  (void)r.render_sixel(known_frame(), 61, 21, CellPixels{10, 20});
  EXPECT_EQ(r.cell_of(0, 0), (std::pair{0, 0}));
  EXPECT_EQ(r.cell_of(160, 120), (std::pair{28, 10}));
}

TEST(SixelRendering, NothingToDrawGivesNoSequence) {
  FrameRenderer r{CellColours::indexed16, true};
  EXPECT_TRUE(r.render_sixel(cv::Mat{}, 61, 21, CellPixels{}).data.empty());
  EXPECT_TRUE(r.render_sixel(known_frame(), 0, 21, CellPixels{}).data.empty());
  EXPECT_TRUE(r.render_sixel(known_frame(), 61, 21, CellPixels{0, 20}).data.empty());
}

TEST(SymbolRendering, CellColoursArePaletteIndicesOfWhatTheyShow) {
  FrameRenderer r{CellColours::indexed16, true};
  const auto g = r.render(known_frame(), 61, 21);
  ASSERT_GT(g.cols, 4);
  // What a cell shows: its background where it is a space, else its foreground.
  const auto shown = [&](int x, int y) {
    const auto& c = g.at(x, y);
    return c.ch == U' ' || c.fg < 0 ? c.bg : c.fg;
  };
  for (int y = 0; y < g.rows; ++y) {
    EXPECT_EQ(shown(1, y) % 8, 1) << "row " << y << ": the left half is red (ANSI 1 or 9)";
    EXPECT_EQ(shown(g.cols - 2, y) % 8, 4) << "row " << y << ": the right half is blue (ANSI 4 or 12)";
  }
}

TEST(SymbolRendering, CellsCarryNoTerminalControl) {
  FrameRenderer r{CellColours::indexed16, true};
  const auto g = r.render(known_frame(), 61, 21);
  ASSERT_GT(g.cols, 0);
  for (const auto& c : g.cells) EXPECT_GE(c.ch, U' ') << "a control character in a cell";
}

}  // namespace
}  // namespace skytrack::gcs
