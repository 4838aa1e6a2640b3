// Comparison of a rendered image with tests/golden/<name>; on mismatch the actual image and a diff are
// saved under ${GSO_BINARY_DIR}/golden-failures/ and their paths are printed.
#pragma once

#include <string>

#include "render/image.h"

namespace gso::render::testing {

std::string goldenDir();
// Adds a gtest failure unless at least `min_fraction` of the pixels match the golden within
// `channel_tolerance` in every channel.
void expectMatchesGolden(const Image& actual, const std::string& name, int channel_tolerance, double min_fraction);

}  // namespace gso::render::testing
