#include "render/text.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <thread>
#include <vector>

namespace gso::render {
namespace {

// The rectangle of pixels that differ from the black background, or an empty one.
cv::Rect inkOf(const cv::Mat& frame) {
  cv::Mat gray(frame.rows, frame.cols, CV_8UC1);
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const auto p = frame.at<cv::Vec3b>(y, x);
      gray.at<uint8_t>(y, x) = std::max({p[0], p[1], p[2]});
    }
  }
  std::vector<cv::Point> pts;
  cv::findNonZero(gray, pts);
  if (pts.empty()) return {};
  int x0 = frame.cols, y0 = frame.rows, x1 = -1, y1 = -1;
  for (const cv::Point& p : pts) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

cv::Mat drawn(const std::string& text, int size, Markup markup, cv::Point origin = {20, 40}) {
  cv::Mat frame(80, 240, CV_8UC3, cv::Scalar::all(0));
  drawText(frame, text, origin, size, cv::Scalar(255, 255, 255), markup);
  return frame;
}

TEST(Text, InkStaysWithinTheMeasuredExtent) {
  for (const std::string text : {"φ of C", "|ω_z| [rad/s]", "x_1, h_1", "C_{11} Ag"}) {
    const TextExtent e = measureText(text, 20, Markup::Subscripts);
    const cv::Rect ink = inkOf(drawn(text, 20, Markup::Subscripts));
    ASSERT_GT(ink.area(), 0) << text;
    // One pixel of anti-aliasing either side; the advance may end short of the ink by a glyph's overhang.
    EXPECT_GE(ink.x, 20 - 2) << text;
    EXPECT_LE(ink.x + ink.width, 20 + e.width + 3) << text;
    EXPECT_GE(ink.y, 40 - e.ascent - 1) << text;
    EXPECT_LE(ink.y + ink.height, 40 + e.descent + 1) << text;
    EXPECT_GT(e.ascent, 10) << text;
  }
}

TEST(Text, AnUnderscoreIsASubscriptOnlyWithMarkup) {
  const TextExtent sub = measureText("ω_z", 20, Markup::Subscripts), plain = measureText("ωz", 20);
  EXPECT_LT(sub.width, plain.width);      // the z is smaller
  EXPECT_GT(sub.descent, plain.descent);  // and lower
  // Plain text keeps the underscore: a scene name such as "fig2_barrel" is drawn as written.
  EXPECT_GT(measureText("fig2_barrel", 20).width, measureText("fig2_barrel", 20, Markup::Subscripts).width);
  // A braced group is one subscript; a trailing underscore stays.
  EXPECT_EQ(measureText("C_{11}", 20, Markup::Subscripts).width,
            measureText("C", 20).width + measureText("11", 14).width);
  // Spaces have an advance and no ink, alone or after a subscript; a subscript is at least 9 px.
  EXPECT_GT(measureText(" ", 16).width, 0);
  EXPECT_EQ(measureText(" ", 16).ascent, 0);
  EXPECT_GT(measureText("a b", 16).width, measureText("ab", 16).width);
  EXPECT_GT(measureText("ω_z ", 16, Markup::Subscripts).width, measureText("ω_z", 16, Markup::Subscripts).width);
  EXPECT_EQ(measureText("x_1", 10, Markup::Subscripts).width, measureText("x", 10).width + measureText("1", 9).width);
  EXPECT_EQ(measureText("a_", 20, Markup::Subscripts).width, measureText("a_", 20).width);
}

TEST(Text, GreekLettersHaveTheirOwnGlyphs) {
  // A font without φ or ω would draw its .notdef box for both; DejaVu Sans draws two different letters, and
  // neither is the box drawn for a code point it has no glyph for (a private-use one).
  const cv::Mat phi = drawn("φ", 30, Markup::Plain), omega = drawn("ω", 30, Markup::Plain),
                missing = drawn("\xf3\xb0\x80\x80", 30, Markup::Plain);
  EXPECT_GT(cv::norm(phi, omega, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(phi, missing, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(omega, missing, cv::NORM_L1), 0.0);
  // φ reaches below the baseline; ω does not.
  EXPECT_GT(measureText("φ", 30).descent, 3);
  EXPECT_LE(measureText("ω", 30).descent, 1);
}

TEST(Text, TheSameTextGivesTheSamePixelsCachedAndOnEveryThread) {
  const cv::Mat first = drawn("|ω_z| = 12.5", 18, Markup::Subscripts);
  const cv::Mat again = drawn("|ω_z| = 12.5", 18, Markup::Subscripts);
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0.0);
  std::vector<cv::Mat> results(4);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < results.size(); ++i) {
    threads.emplace_back([&, i] { results[i] = drawn("|ω_z| = 12.5", 18, Markup::Subscripts); });
  }
  for (auto& t : threads) t.join();
  for (const cv::Mat& r : results) EXPECT_EQ(cv::norm(first, r, cv::NORM_INF), 0.0);
}

TEST(Text, TextPastTheFrameIsClipped) {
  for (const cv::Point origin : {cv::Point(-30, 10), cv::Point(230, 79), cv::Point(-500, -500), cv::Point(100, 200)}) {
    const cv::Mat f = drawn("φ of C", 24, Markup::Plain, origin);
    EXPECT_EQ(f.rows, 80);
  }
  EXPECT_EQ(inkOf(drawn("φ of C", 24, Markup::Plain, {-500, -500})).area(), 0);
  EXPECT_GT(inkOf(drawn("φ of C", 24, Markup::Plain, {-30, 10})).area(), 0);
}

}  // namespace
}  // namespace gso::render
