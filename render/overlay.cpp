#include "render/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/error.h"
#include "render/text.h"

namespace gso::render {
namespace {

// Sizes are designed at 720p and scaled with the frame height; below 0.7 the tick labels (9 px) stop being
// legible, so smaller frames keep that size and the panel takes a larger share of the width instead.
double uiScale(int height) { return std::clamp(height / 720.0, 0.7, 4.0); }

const cv::Scalar kText(236, 238, 240);
const cv::Scalar kDimText(170, 176, 184);
const cv::Scalar kAxis(150, 156, 164);
const cv::Scalar kGrid(70, 76, 84);
constexpr double kPanelOpacity = 0.62;  // dark enough for text over a bright sky, light enough to see through
constexpr double kPanelGrey = 22.0;

struct Style {
  double s;
  int label_font, tick_font, header_font;  // [px] font sizes (em heights)
  int thickness, margin, pad;
  explicit Style(int height)
      : s(uiScale(height)),
        label_font(static_cast<int>(std::lround(16 * s))),
        tick_font(static_cast<int>(std::lround(13 * s))),
        header_font(static_cast<int>(std::lround(18 * s))),
        thickness(s >= 1.6 ? 2 : 1),
        margin(static_cast<int>(std::lround(10 * s))),
        pad(static_cast<int>(std::lround(8 * s))) {}
};

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// (advance, ascent) of `text`, and its descent in `baseline`, as cv::getTextSize reports them.
cv::Size textSize(const std::string& text, int size, int* baseline = nullptr) {
  const TextExtent e = measureText(text, size, Markup::Subscripts);
  if (baseline) *baseline = e.descent;
  return {e.width, e.ascent};
}

PixelRect headerRect(int width, int height, const OverlayData& data) {
  const Style st(height);
  const auto lines = splitLines(data.header);
  if (lines.empty()) return {};
  // Every line is as high as the font's "Ag|", so the box does not jitter as the numbers in it change.
  const TextExtent line = measureText("Ag|", st.header_font);
  int w = 0, h = 0;
  for (const auto& l : lines) {
    w = std::max(w, measureText(l, st.header_font).width);
    h += line.ascent + line.descent + st.pad / 2;
  }
  PixelRect r{st.margin, st.margin, w + 2 * st.pad, h + st.pad};
  r.width = std::min(r.width, width - 2 * st.margin);
  r.height = std::min(r.height, height - 2 * st.margin);
  return r;
}

PixelRect panelRect(int width, int height) {
  const Style st(height);
  const int w = std::min(width - 2 * st.margin,
                         std::max(static_cast<int>(std::lround(0.34 * width)), static_cast<int>(300 * st.s)));
  return {width - w - st.margin, st.margin, w, height - 2 * st.margin};
}

void shadePanel(cv::Mat& frame, const PixelRect& r) {
  if (r.width <= 0 || r.height <= 0) return;
  cv::Mat roi = frame(cv::Rect(r.x, r.y, r.width, r.height));
  roi.convertTo(roi, -1, 1.0 - kPanelOpacity, kPanelOpacity * kPanelGrey);
}

// A "nice" step (1, 2 or 5 times a power of ten) giving about `target` intervals over `range`.
double niceStep(double range, int target) {
  const double raw = range / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

std::string formatTick(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v);
  return buf;
}

void visibleRange(const Chart& c, double t0, double t1, double& lo, double& hi) {
  if (c.y_max > c.y_min) {
    lo = c.y_min;
    hi = c.y_max;
    return;
  }
  lo = INFINITY;
  hi = -INFINITY;
  for (const Series& s : c.series) {
    for (size_t i = 0; i < s.t.size() && i < s.v.size(); ++i) {
      if (s.t[i] < t0 || s.t[i] > t1 || !std::isfinite(s.v[i])) continue;
      lo = std::min(lo, s.v[i]);
      hi = std::max(hi, s.v[i]);
    }
  }
  if (!(lo <= hi)) {
    lo = -1.0;
    hi = 1.0;
  }
  if (hi - lo < 1e-9) {
    const double d = std::max(1e-3, 0.1 * std::abs(lo));
    lo -= d;
    hi += d;
  }
  const double padding = 0.08 * (hi - lo);
  lo -= padding;
  hi += padding;
}

void drawChart(cv::Mat& frame, const Chart& chart, const cv::Rect& box, const OverlayData& data, const Style& st,
               bool last) {
  int base = 0;
  const cv::Size label_sz = textSize("Ag", st.label_font, &base);
  const cv::Size tick_sz = textSize("0", st.tick_font);
  const int line_h = label_sz.height + base + st.pad / 2;
  int y = box.y + label_sz.height + st.pad / 2;
  drawText(frame, chart.title, {box.x + st.pad, y}, st.label_font, kText, Markup::Subscripts);
  const int title_w = textSize(chart.title, st.label_font).width;
  drawText(frame, chart.y_label, {box.x + st.pad + title_w + 2 * st.pad, y}, st.label_font, kDimText,
           Markup::Subscripts);

  // Legend: one row of coloured line samples with names, wrapped when the panel is narrow.
  y += line_h;
  int x = box.x + st.pad;
  const int sample = static_cast<int>(18 * st.s);
  for (const Series& s : chart.series) {
    const int w = sample + st.pad / 2 + textSize(s.name, st.tick_font).width + st.pad * 2;
    if (x + w > box.x + box.width && x > box.x + st.pad) {
      x = box.x + st.pad;
      y += line_h;
    }
    const cv::Scalar col(s.color[0], s.color[1], s.color[2]);
    cv::line(frame, {x, y - tick_sz.height / 2}, {x + sample, y - tick_sz.height / 2}, col, st.thickness + 1,
             cv::LINE_AA);
    drawText(frame, s.name, {x + sample + st.pad / 2, y}, st.tick_font, kText, Markup::Subscripts);
    x += w;
  }

  const double t1 = data.t_now, t0 = data.t_now - data.window_s;
  double lo = 0, hi = 0;
  visibleRange(chart, t0, t1, lo, hi);
  const double ystep = niceStep(hi - lo, 4);
  int ytick_w = 0;
  for (double v = std::ceil(lo / ystep) * ystep; v <= hi + 1e-9 * ystep; v += ystep) {
    ytick_w = std::max(ytick_w, textSize(formatTick(v, ystep), st.tick_font).width);
  }
  const int plot_x = box.x + st.pad + ytick_w + st.pad;
  const int plot_y = y + st.pad;
  const int plot_w = box.x + box.width - st.pad - plot_x;
  const int plot_h = box.y + box.height - plot_y - tick_sz.height - 2 * st.pad;
  if (plot_w < 10 || plot_h < 10) return;
  const cv::Rect plot(plot_x, plot_y, plot_w, plot_h);
  auto px = [&](double t) { return plot.x + (t - t0) / (t1 - t0) * plot.width; };
  auto py = [&](double v) { return plot.y + plot.height - (std::clamp(v, lo, hi) - lo) / (hi - lo) * plot.height; };

  for (double v = std::ceil(lo / ystep) * ystep; v <= hi + 1e-9 * ystep; v += ystep) {
    const int yy = static_cast<int>(std::lround(py(v)));
    cv::line(frame, {plot.x, yy}, {plot.x + plot.width, yy}, kGrid, 1, cv::LINE_AA);
    cv::line(frame, {plot.x - st.pad / 2, yy}, {plot.x, yy}, kAxis, 1, cv::LINE_AA);
    const std::string label = formatTick(v, ystep);
    const int lw = textSize(label, st.tick_font).width;
    drawText(frame, label, {plot.x - st.pad - lw, yy + tick_sz.height / 2}, st.tick_font, kDimText);
  }
  const double tstep = niceStep(data.window_s, 5);
  for (double t = std::ceil(t0 / tstep) * tstep; t <= t1 + 1e-9 * tstep; t += tstep) {
    if (t < -1e-9 * tstep) continue;  // the run starts at 0: no ticks before it
    const int xx = static_cast<int>(std::lround(px(t)));
    cv::line(frame, {xx, plot.y}, {xx, plot.y + plot.height}, kGrid, 1, cv::LINE_AA);
    cv::line(frame, {xx, plot.y + plot.height}, {xx, plot.y + plot.height + st.pad / 2}, kAxis, 1, cv::LINE_AA);
    const std::string label = formatTick(t, tstep);
    // Centred under its tick, but kept inside the chart's box: the last label of a window ending at a round
    // time ("1800") would otherwise be cut at the panel's edge.
    const int lw = textSize(label, st.tick_font).width;
    const int lx = std::max(box.x, std::min(xx - lw / 2, box.x + box.width - 1 - lw));  // wider than the box: left
    drawText(frame, label, {lx, plot.y + plot.height + st.pad / 2 + tick_sz.height + 2}, st.tick_font, kDimText);
  }
  if (last) {
    const std::string unit = "t [s]";
    const int uw = textSize(unit, st.tick_font).width;
    drawText(frame, unit, {plot.x + plot.width - uw, plot.y - st.pad / 2}, st.tick_font, kDimText);
  }
  cv::rectangle(frame, plot, kAxis, 1, cv::LINE_AA);

  // Curves in a view of the plot box, so OpenCV clips them to it; 4 fractional bits keep them smooth.
  cv::Mat area = frame(plot);
  constexpr int kShift = 4;
  const double k = 1 << kShift;
  for (const Series& s : chart.series) {
    std::vector<cv::Point> pts;
    const size_t n = std::min(s.t.size(), s.v.size());
    for (size_t i = 0; i < n; ++i) {
      const bool next_visible = i + 1 < n && s.t[i + 1] >= t0;
      if (s.t[i] > t1 || (s.t[i] < t0 && !next_visible) || !std::isfinite(s.v[i])) continue;
      pts.emplace_back(static_cast<int>(std::lround((px(s.t[i]) - plot.x) * k)),
                       static_cast<int>(std::lround((py(s.v[i]) - plot.y) * k)));
    }
    if (pts.size() < 2) continue;
    // A curve w = st.thickness + 1 pixels wide as 1-pixel anti-aliased polylines offset by (i, j) pixels for
    // i + j < w, a triangle of offsets that widens it at every slope: OpenCV draws 1-pixel AA lines with a
    // fast incremental algorithm but wider ones as polygons with round joints, 5x slower per segment, which
    // made the curves most of the overlay's cost (5 ms of a 720p frame with five 400-point series).
    const cv::Scalar color(s.color[0], s.color[1], s.color[2]);
    const int w = st.thickness + 1;
    for (int i = 0; i < w; ++i) {
      for (int j = 0; i + j < w; ++j) {
        const cv::Point offset(i << kShift, j << kShift);
        for (auto& q : pts) q += offset;
        cv::polylines(area, pts, false, color, 1, cv::LINE_AA, kShift);
        for (auto& q : pts) q -= offset;
      }
    }
  }
}

}  // namespace

std::vector<PixelRect> overlayRegions(int width, int height, const OverlayData& data) {
  std::vector<PixelRect> r{headerRect(width, height, data)};
  if (!data.charts.empty()) r.push_back(panelRect(width, height));
  return r;
}

void drawOverlay(Image& image, const OverlayData& data) {
  GSO_CHECK(static_cast<size_t>(image.width) * image.height * 3 == image.rgb.size(), "image size mismatch");
  if (!(data.window_s > 0.0)) throw UserError("overlay: window_s = " + std::to_string(data.window_s) + " must be > 0");
  cv::Mat frame(image.height, image.width, CV_8UC3, image.rgb.data());
  const Style st(image.height);

  const PixelRect header = headerRect(image.width, image.height, data);
  if (header.width > 0) {
    shadePanel(frame, header);
    const TextExtent line_extent = measureText("Ag|", st.header_font);
    int y = header.y + st.pad / 2;
    for (const auto& line : splitLines(data.header)) {
      y += line_extent.ascent + st.pad / 2;
      drawText(frame, line, {header.x + st.pad, y}, st.header_font, kText);
      y += line_extent.descent;
    }
  }
  if (data.charts.empty()) return;
  const PixelRect panel = panelRect(image.width, image.height);
  shadePanel(frame, panel);
  const int n = static_cast<int>(data.charts.size());
  const int chart_h = panel.height / n;
  for (int i = 0; i < n; ++i) {
    const cv::Rect box(panel.x, panel.y + i * chart_h, panel.width, chart_h);
    // Clip to the panel so nothing escapes it even with long titles.
    cv::Mat panel_view = frame(cv::Rect(panel.x, panel.y, panel.width, panel.height));
    cv::Rect local(box.x - panel.x, box.y - panel.y, box.width, box.height);
    drawChart(panel_view, data.charts[i], local, data, st, i == n - 1);
  }
}

}  // namespace gso::render
