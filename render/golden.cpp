#include "render/golden.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace gso::render {
ImageCompare compareImages(const Image& a, const Image& b, int channel_tolerance) {
  ImageCompare c;
  c.same_size = a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size();
  if (!c.same_size || a.rgb.empty()) return c;
  size_t ok = 0;
  for (size_t i = 0; i < a.rgb.size(); i += 3) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(a.rgb[i + k]) - int(b.rgb[i + k])));
    c.max_diff = std::max(c.max_diff, worst);
    if (worst <= channel_tolerance) ++ok;
  }
  c.fraction_ok = static_cast<double>(ok) / (a.rgb.size() / 3);
  return c;
}

bool writePng(const std::string& path, const Image& image) {
  if (image.rgb.empty()) return false;
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  try {
    return cv::imwrite(path, bgr);
  } catch (const cv::Exception&) {
    return false;
  }
}

Image readPng(const std::string& path) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw UserError("cannot read image '" + path + "'");
  Image img(bgr.cols, bgr.rows);
  cv::Mat rgb(img.height, img.width, CV_8UC3, img.rgb.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return img;
}

void writeDiffImage(const std::string& path, const Image& a, const Image& b, int channel_tolerance) {
  const int w = std::max(a.width, b.width), h = std::max(a.height, b.height);
  Image d(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* out = d.pixel(x, y);
      if (x >= a.width || y >= a.height || x >= b.width || y >= b.height) {
        out[0] = 255;  // outside one of the images: magenta
        out[2] = 255;
        continue;
      }
      int worst = 0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(a.pixel(x, y)[k]) - int(b.pixel(x, y)[k])));
      const uint8_t g = static_cast<uint8_t>(std::min(255, worst * 8));
      if (worst > channel_tolerance) {
        out[0] = 255;
        out[1] = out[2] = static_cast<uint8_t>(255 - std::min(255, worst * 2));
      } else {
        out[0] = out[1] = out[2] = g;
      }
    }
  }
  writePng(path, d);
}

}  // namespace gso::render
