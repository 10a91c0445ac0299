#include "core/camera_spec.h"

#include <cctype>

namespace aotrack::core {

bool valid_camera_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

const char* to_string(FramesKind k) { return k == FramesKind::kImages ? "images" : "video"; }

}  // namespace aotrack::core
