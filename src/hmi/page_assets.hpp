#pragma once
// The page's files (src/hmi/page/), compiled into the daemon by src/hmi/embed_page.cmake: the
// only things served, by exact path; nothing is ever read from disk.
#include <string_view>

namespace contourd::hmi {

struct PageAsset {
  std::string_view path;  ///< "/hmi.js"; index.html is also "/"
  std::string_view content_type;
  std::string_view body;
};

/// The asset at `path`, or nullptr.
const PageAsset* find_page_asset(std::string_view path);

}  // namespace contourd::hmi
