// jointdyn/io/xml_text.hpp: text escaped for XML and HTML (JUnit files, the report's SVG/HTML).
#pragma once
#include <string>

namespace jointdyn::io {

//! & < > " ' as entities; control characters other than tab, LF and CR (not allowed in XML 1.0)
//! as the visible text \xNN.
std::string xml_escape(const std::string& text);

}  // namespace jointdyn::io
