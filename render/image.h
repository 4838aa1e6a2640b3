// An 8-bit RGB frame with a top-left origin: the common currency of renderer, overlay, encoder and goldens.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gso::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // row-major, row 0 at the top, 3 bytes per pixel in R, G, B order

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0) {}
  void resize(int w, int h) {
    width = w;
    height = h;
    rgb.resize(static_cast<size_t>(w) * h * 3);
  }
  uint8_t* pixel(int x, int y) { return rgb.data() + (static_cast<size_t>(y) * width + x) * 3; }
  const uint8_t* pixel(int x, int y) const { return rgb.data() + (static_cast<size_t>(y) * width + x) * 3; }
};

}  // namespace gso::render
