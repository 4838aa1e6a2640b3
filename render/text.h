// Overlay text in a real font (DejaVu Sans through OpenCV's FreeType module), so labels carry the paper's
// symbols: φ, ω_z, x₁. Text is UTF-8; with Markup::Subscripts a '_' starts a subscript, of the next character
// or of a {braced} group ("ω_z", "C_{11}"), while Markup::Plain draws every character as it stands (a scene
// name such as "fig2_barrel").
//
// Shaping a string with FreeType and HarfBuzz costs about 40 µs, ten times a Hershey string, and an overlay
// draws some 40 strings a frame; nearly all of them (titles, ticks, legends) repeat from frame to frame, so
// each (string, size) is shaped once into a coverage mask and later drawn by blending that mask. The cache is
// per thread, as FreeType's objects are not thread-safe, and bounded (4096 strings, 8 MiB of masks).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace gso::render {

// The font file, from Debian's fonts-dejavu-core (installed by scripts/setup).
inline constexpr const char* kOverlayFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

enum class Markup { Plain, Subscripts };

struct TextExtent {
  int width = 0;    // [px] advance of the whole string, subscripts included
  int ascent = 0;   // [px] above the baseline
  int descent = 0;  // [px] below the baseline (subscripts reach lower than plain text)
};

// The extent of `text` at a font size of `size_px` pixels (the em height). Throws UserError when the font
// file is missing or unreadable.
TextExtent measureText(const std::string& text, int size_px, Markup markup = Markup::Plain);

// Draws `text` with its baseline starting at `origin` (x, y in pixels), in `color` (the frame's channel order),
// blended over an 8-bit, 3-channel frame; parts outside the frame are clipped.
void drawText(cv::Mat& frame, const std::string& text, cv::Point origin, int size_px, const cv::Scalar& color,
              Markup markup = Markup::Plain);

}  // namespace gso::render
