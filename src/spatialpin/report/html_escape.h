#pragma once

#include <string>
#include <string_view>

namespace spatialpin {

// Text for HTML element content and quoted attribute values: & < > " ' as
// entities. Invalid UTF-8 bytes become U+FFFD, so a reply or a file name in
// any encoding cannot break the document.
std::string HtmlEscape(std::string_view text);

}  // namespace spatialpin
