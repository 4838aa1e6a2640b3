#include "render/text.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <vector>

#include "core/error.h"

namespace gso::render {
namespace {

// A subscript is drawn at 70 % of the size, its baseline lowered by 22 % of the size.
constexpr double kSubScale = 0.7;
constexpr double kSubDrop = 0.22;

struct Piece {
  std::string text;
  bool sub = false;
};

// Splits "ω_z [rad/s]" into "ω", sub "z", " [rad/s]"; "C_{11}" into "C", sub "11". A '_' at the end stays.
std::vector<Piece> pieces(const std::string& s, Markup markup) {
  if (markup == Markup::Plain) return {{s, false}};
  std::vector<Piece> out(1);
  for (size_t i = 0; i < s.size();) {
    if (s[i] == '_' && i + 1 < s.size()) {
      size_t begin = i + 1, end;
      if (s[begin] == '{' && s.find('}', begin) != std::string::npos) {
        end = s.find('}', begin);
        ++begin;
        i = end + 1;
      } else {
        // One UTF-8 character: its lead byte gives its length.
        const auto lead = static_cast<unsigned char>(s[begin]);
        const size_t len = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xe ? 3 : 4;
        end = std::min(s.size(), begin + len);
        i = end;
      }
      out.push_back({s.substr(begin, end - begin), true});
      out.push_back({});
      continue;
    }
    out.back().text += s[i++];
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const Piece& p) { return p.text.empty(); }), out.end());
  return out;
}

// One shaped string: its coverage (0-255) cropped to the ink, placed relative to the pen position.
struct Shaped {
  cv::Mat coverage;  // CV_8UC1, empty for a string without ink (spaces)
  cv::Point offset;  // top left of `coverage` relative to the origin on the baseline
  int advance = 0;   // [px]
  int ascent = 0;    // [px] ink above the baseline
  int descent = 0;   // [px] ink below it
};

class Font {
 public:
  Font() {
    if (!std::ifstream(kOverlayFontPath)) {
      throw UserError(std::string("the overlay's font '") + kOverlayFontPath +
                      "' cannot be read: install Debian's fonts-dejavu-core (scripts/setup does)");
    }
    ft_ = cv::freetype::createFreeType2();
    ft_->loadFontData(kOverlayFontPath, 0);
  }

  const Shaped& shaped(const std::string& text, int size) {
    std::string key = text;
    key += '\0';
    key += std::to_string(size);
    const auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    // Strings that change every frame (the header's time) must not pile up: the cache is emptied at 4096
    // strings or 8 MiB of masks, whichever comes first (a 2160p header line is about 80 kB).
    if (cache_.size() >= 4096 || bytes_ > (8u << 20)) {
      cache_.clear();
      bytes_ = 0;
    }
    Shaped shaped = shape(text, size);
    bytes_ += shaped.coverage.total();
    return cache_.emplace(std::move(key), std::move(shaped)).first->second;
  }

 private:
  // What depends on the size alone, found once per size.
  struct SizeMetrics {
    // FreeType2::putText places its origin at the text's top, by a size-dependent amount: the baseline's row
    // is the bottom of an "H" drawn at the same origin.
    int baseline_below_origin = 0;
    // The advance over a string is measured between two bars: getTextSize alone gives the ink's width (no
    // side bearings, and for a string of spaces a negative height), so the bars' own width is subtracted.
    int bars_width = 0;
  };

  const SizeMetrics& metrics(int size) {
    const auto it = metrics_.find(size);
    if (it != metrics_.end()) return it->second;
    SizeMetrics m;
    const int margin = size;
    cv::Mat canvas(3 * size + 2 * margin, 2 * size + 2 * margin, CV_8UC3, cv::Scalar::all(0));
    ft_->putText(canvas, "H", {margin, margin}, size, cv::Scalar::all(255), -1, cv::LINE_AA, false);
    cv::Mat gray;
    cv::extractChannel(canvas, gray, 0);
    const cv::Rect h = cv::boundingRect(gray > 127);
    m.baseline_below_origin = std::max(margin, h.y + h.height) - margin;
    int base = 0;
    m.bars_width = ft_->getTextSize("||", size, -1, &base).width;
    return metrics_[size] = m;
  }

  Shaped shape(const std::string& text, int size) {
    const SizeMetrics& sm = metrics(size);
    Shaped s;
    int base = 0;
    const cv::Size bars = ft_->getTextSize("|" + text + "|", size, -1, &base);
    s.advance = std::max(0, bars.width - sm.bars_width);
    const int m = size;  // room for overhangs on every side
    const int baseline = m + sm.baseline_below_origin;
    cv::Mat canvas(std::max(bars.height, 0) + std::max(base, 0) + 2 * m + size, s.advance + 2 * m + 2 * size, CV_8UC3,
                   cv::Scalar::all(0));
    ft_->putText(canvas, text, {m, m}, size, cv::Scalar::all(255), -1, cv::LINE_AA, false);
    cv::Mat gray;
    cv::extractChannel(canvas, gray, 0);
    const cv::Rect ink = cv::boundingRect(gray);
    if (ink.area() == 0) return s;
    s.coverage = gray(ink).clone();
    s.offset = {ink.x - m, ink.y - baseline};
    s.ascent = std::max(0, baseline - ink.y);
    s.descent = std::max(0, ink.y + ink.height - baseline);
    return s;
  }

  cv::Ptr<cv::freetype::FreeType2> ft_;
  std::unordered_map<std::string, Shaped> cache_;
  size_t bytes_ = 0;  // of the masks in cache_
  std::map<int, SizeMetrics> metrics_;
};

Font& threadFont() {
  thread_local Font font;
  return font;
}

// At least 9 px (or the text's own size below that): smaller, a subscript z is a dash.
int subSize(int size) { return std::max(static_cast<int>(std::lround(kSubScale * size)), std::min(size, 9)); }
int subDrop(int size) { return static_cast<int>(std::lround(kSubDrop * size)); }

// dst += (color - dst) * coverage / 255, per channel, over the part of `s` at `pen` that lies in the frame.
void blend(cv::Mat& frame, const Shaped& s, cv::Point pen, const cv::Scalar& color) {
  if (s.coverage.empty()) return;
  const cv::Rect at(pen + s.offset, s.coverage.size());
  const cv::Rect clip = at & cv::Rect(0, 0, frame.cols, frame.rows);
  if (clip.area() == 0) return;
  const int c[3] = {static_cast<int>(color[0]), static_cast<int>(color[1]), static_cast<int>(color[2])};
  for (int y = clip.y; y < clip.y + clip.height; ++y) {
    const uint8_t* a = s.coverage.ptr<uint8_t>(y - at.y) + (clip.x - at.x);
    uint8_t* d = frame.ptr<uint8_t>(y) + 3 * clip.x;
    for (int x = 0; x < clip.width; ++x, d += 3) {
      const int w = a[x];
      if (w == 0) continue;
      for (int k = 0; k < 3; ++k) d[k] = static_cast<uint8_t>((d[k] * (255 - w) + c[k] * w + 127) / 255);
    }
  }
}

}  // namespace

TextExtent measureText(const std::string& text, int size_px, Markup markup) {
  Font& font = threadFont();
  TextExtent e;
  for (const Piece& p : pieces(text, markup)) {
    const Shaped& s = font.shaped(p.text, p.sub ? subSize(size_px) : size_px);
    const int drop = p.sub ? subDrop(size_px) : 0;
    e.width += s.advance;
    e.ascent = std::max(e.ascent, s.ascent - drop);
    e.descent = std::max(e.descent, s.descent + drop);
  }
  return e;
}

void drawText(cv::Mat& frame, const std::string& text, cv::Point origin, int size_px, const cv::Scalar& color,
              Markup markup) {
  GSO_CHECK(frame.type() == CV_8UC3, "drawText needs an 8-bit, 3-channel frame");
  Font& font = threadFont();
  cv::Point pen = origin;
  for (const Piece& p : pieces(text, markup)) {
    const Shaped& s = font.shaped(p.text, p.sub ? subSize(size_px) : size_px);
    blend(frame, s, pen + cv::Point(0, p.sub ? subDrop(size_px) : 0), color);
    pen.x += s.advance;
  }
}

}  // namespace gso::render
