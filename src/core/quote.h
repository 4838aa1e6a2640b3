// How a value the user gave is quoted back in a message: between single quotes, control characters (a NUL among
// them, which would cut the message short) escaped, and at most about 80 characters of it, so that a
// 100 000-digit value is named without being echoed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gso {

// "'abc'"; "'a\x00b'"; "'12345...6789' (100000 characters)".
std::string quoteValue(std::string_view text);

// The places a search looked in, each between single quotes, as given: "'/a/scenes', '/b/scenes'"; "" for none.
std::string quotePlaces(const std::vector<std::string>& places);

}  // namespace gso
