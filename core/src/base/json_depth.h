#pragma once
// Private to core: how deep JSON text nests, found by one pass over its characters before
// any parser builds values from it (a file nested a million deep would exhaust the stack
// of a recursive reader, and nlohmann's callback parser, the other way to limit depth, is
// two orders of magnitude slower on a large file under the sanitizers).

#include <cstddef>
#include <string_view>

namespace posemls::detail {

/// True when arrays and objects in `text` nest more than `limit` levels deep (strings
/// skipped). Malformed text is left to the parser to name.
inline bool jsonNestedDeeperThan(std::string_view text, std::size_t limit) {
  std::size_t depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return false;
}

}  // namespace posemls::detail
