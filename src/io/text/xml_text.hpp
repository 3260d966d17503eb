// jointdyn/io/text/xml_text.hpp: text escaped for XML and HTML (JUnit files, the report's SVG/HTML).
#pragma once
#include <string>

namespace jointdyn::io {

//! & < > " ' as entities; control characters other than tab, LF and CR (not allowed in XML 1.0)
//! as the visible text \xNN, and so are bytes that are not UTF-8 (escape_invalid_utf8).
std::string xml_escape(const std::string& text);

}  // namespace jointdyn::io
