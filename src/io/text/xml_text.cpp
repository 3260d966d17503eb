// jointdyn/io/text/xml_text.cpp
#include "io/text/xml_text.hpp"

#include <cstdio>

#include "io/writers/output.hpp"

namespace jointdyn::io {

std::string xml_escape(const std::string& text) {
  std::string o;
  for (unsigned char c : escape_invalid_utf8(text)) {  // XML is UTF-8 here: "caf\xe9", not a bad byte
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          char b[8];
          std::snprintf(b, sizeof b, "\\x%02x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o;
}

}  // namespace jointdyn::io
