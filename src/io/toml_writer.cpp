#include "gransph/io/toml_writer.hpp"

#include <cstdio>

namespace gransph::io {

std::string toml_quote(std::string_view s) {
  std::string o = "\"";
  o.reserve(s.size() + 2);
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\b': o += "\\b"; break;
      case '\t': o += "\\t"; break;
      case '\n': o += "\\n"; break;
      case '\f': o += "\\f"; break;
      case '\r': o += "\\r"; break;
      default:
        if (u < 0x20 || u == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(u));
          o += buf;
        } else {
          o += ch;
        }
    }
  }
  return o + "\"";
}

}  // namespace gransph::io
