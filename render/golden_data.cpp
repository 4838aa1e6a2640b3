#include "render/golden_data.h"

#include <cmath>

namespace gso::render {

TrailPoints goldenTrail() {
  TrailPoints t;
  for (int i = 0; i <= 80; ++i) {
    const double s = i / 80.0;
    t.push_back({-3.2 * (1.0 - s), 1.6 * (1.0 - s) * (1.0 - s) - 0.4 * std::sin(M_PI * s), 0.0});
  }
  return t;
}

OverlayData goldenOverlayData() {
  OverlayData d;
  d.header = "scene: sphere_speed   seed: 42\nt = 60.00 s   reward (speed): 0.873 m/s";
  d.t_now = 60.0;  // a tick and its label at the right edge
  d.window_s = 30.0;
  Chart sensors{"sensors", "x_i [m]", -0.25, 0.25, {}};
  const std::array<std::array<uint8_t, 3>, 3> colors{{{235, 80, 60}, {90, 200, 100}, {90, 140, 245}}};
  for (int i = 0; i < 3; ++i) sensors.series.push_back({"x_" + std::to_string(i + 1), colors[i], {}, {}});
  Chart phi{"φ of C", "[rad]", 0.0, 0.0, {{"φ", {240, 200, 60}, {}, {}}}};
  Chart speed{
      "spin", "|ω_z| [rad/s]", 0.0, 0.0, {{"|ω_z|", {230, 230, 230}, {}, {}}, {"mean", {200, 120, 230}, {}, {}}}};
  for (int k = 0; k <= 60 * 20; ++k) {
    const double t = k / 20.0;
    for (int i = 0; i < 3; ++i) {
      sensors.series[i].t.push_back(t);
      sensors.series[i].v.push_back(0.18 * std::sin(2 * M_PI * (0.11 + 0.05 * i) * t + i));
    }
    phi.series[0].t.push_back(t);
    phi.series[0].v.push_back(std::fmod(0.35 * t, 2 * M_PI) - M_PI);
    speed.series[0].t.push_back(t);
    speed.series[0].v.push_back(0.8 + 0.3 * std::sin(0.7 * t) + 0.1 * std::sin(3.1 * t));
    speed.series[1].t.push_back(t);
    speed.series[1].v.push_back(0.8 * (1.0 - std::exp(-t / 8.0)));
  }
  d.charts = {sensors, phi, speed};
  return d;
}

RenderParams goldenRenderParams() {
  RenderParams p;
  p.width = 320;
  p.height = 240;
  p.shadows = true;
  p.msaa = 4;
  p.trail = true;
  return p;
}

Image goldenOverlayBackground() {
  Image img(kGoldenOverlayWidth, kGoldenOverlayHeight);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      uint8_t* px = img.pixel(x, y);
      const bool tile = ((x / 40) + (y / 40)) % 2 == 0;
      px[0] = static_cast<uint8_t>(120 + y * 100 / img.height + (tile ? 20 : 0));
      px[1] = static_cast<uint8_t>(150 + y * 60 / img.height);
      px[2] = static_cast<uint8_t>(200 - y * 80 / img.height);
    }
  }
  return img;
}

}  // namespace gso::render
