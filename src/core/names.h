// The one rule for text that becomes part of a path, a job script or a figure: which characters are control
// characters, and which names can name a file or directory (a scene's name is outputs/NAME; a sweep's cell is
// named from its grid values). Every check of gso's for either uses these.
#pragma once

#include <string_view>

namespace gso {

// C0 controls (U+0000 to U+001F: NUL, tab, newline, ...), DEL (U+007F) and the C1 controls (U+0080 to U+009F, as
// UTF-8 encodes them: 0xC2 0x80 to 0xC2 0x9F). A newline in a path would start a new line of a script or a message;
// the others are invisible or cut text short.
bool hasControlCharacter(std::string_view text);

// A name that can name a file or directory on every system gso runs on: not empty, no '/', not '.' or '..', no
// control character, at most kMaxNameBytes bytes: what a file system takes as one name (Linux's NAME_MAX), so every
// name an earlier gso made (a sweep's cell joins several values) is still one.
inline constexpr std::string_view::size_type kMaxNameBytes = 255;
inline constexpr const char* kPlainNameRule = "no '/', not '.' or '..', no control characters, at most 255 bytes";
bool isPlainName(std::string_view name);

}  // namespace gso
