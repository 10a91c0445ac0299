// libFuzzer target: sequence.yaml and camera-file parsing and validation, then saving the result
// back to text and parsing that again (it must parse).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "config/camera_yaml.h"
#include "sequence/sequence_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aotrack;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Camera `file:` references resolve in a folder that does not exist: no disk reads.
  auto seq = sequence::parse_sequence_yaml(text, "sequence.yaml", "/nonexistent-aotrack-fuzz");
  if (seq) {
    const std::string again = sequence::sequence_yaml_string(*seq);
    auto back = sequence::parse_sequence_yaml(again, "again.yaml", "/nonexistent-aotrack-fuzz");
    if (!back) std::abort();  // what we write we must read
  }
  auto cam = config::parse_camera_yaml(text, "camera.yaml");
  if (cam) {
    auto back = config::parse_camera_yaml(config::camera_yaml_string(*cam), "again.yaml");
    if (!back) std::abort();
  }
  return 0;
}
