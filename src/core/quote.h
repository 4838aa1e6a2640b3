// How a value the user gave is quoted back in a message: between single quotes, control characters (a NUL among
// them, which would cut the message short) escaped, and at most about 80 characters of it, so that a
// 100 000-digit value is named without being echoed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gso {

// "'abc'"; "'a\x00b'"; "'a\ufeffb'" (a byte order mark: invisible characters are shown by their code points);
// "'12345...6789' (100000 characters)".
std::string quoteValue(std::string_view text);

// The text whole, its control and invisible characters escaped as quoteValue escapes them: a path in a report
// line ("-> a\nb", not a line break).
std::string escapeInvisible(std::string_view text);

// The places a search looked in, each between single quotes, as given: "'/a/scenes', '/b/scenes'"; "" for none.
std::string quotePlaces(const std::vector<std::string>& places);

}  // namespace gso
