#pragma once
// The live page's files (app/web/), compiled into the binary by app/web/embed_assets.cmake.

#include <string_view>
#include <vector>

namespace aotrack::app {

struct WebAsset {
  std::string_view path;  // as served: "/index.html"
  std::string_view content_type;
  std::string_view body;
};

// Every file of app/web, immutable.
const std::vector<WebAsset>& web_assets();

}  // namespace aotrack::app
