#pragma once
// Test helpers: a file's whole content as a string, and a string written as a file's content
// (both byte for byte).

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace aotrack::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void spit(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace aotrack::test
