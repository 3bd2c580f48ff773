#include "cluster/data_fingerprint.hpp"

#include <fstream>
#include <sstream>
#include <string>

namespace graspctl::cluster {
namespace {

constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

void mix(std::uint64_t& h, unsigned char byte) {
  h = (h ^ byte) * kFnvPrime;
}

}  // namespace

std::uint64_t data_fingerprint(const std::filesystem::path& dir) {
  std::uint64_t h = kFnvOffset;
  for (const char* name : {"hands/dlr_hit2.toml", "objects.toml"}) {
    std::ifstream in(dir / name, std::ios::binary);
    std::ostringstream content;
    if (in) content << in.rdbuf();
    const std::string bytes = content.str();
    for (int i = 0; i < 8; ++i)
      mix(h, static_cast<unsigned char>(bytes.size() >> (8 * i)));
    for (char c : bytes)
      mix(h, static_cast<unsigned char>(c));
  }
  return h;
}

}  // namespace graspctl::cluster
