// A test mesh file: a box of the given edges centred on the origin as a binary STL of its 12
// outward triangles (the 80-byte header blank, the normals zero: readers compute their own).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace cgrasp::test {

inline std::string box_stl(double x, double y, double z) {
  const auto corner = [&](int i) {
    return std::array<float, 3>{static_cast<float>((i & 1 ? 0.5 : -0.5) * x),
                                static_cast<float>((i & 2 ? 0.5 : -0.5) * y),
                                static_cast<float>((i & 4 ? 0.5 : -0.5) * z)};
  };
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::string out(80, ' ');
  const std::uint32_t count = 12;
  out.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : faces) {
    out.append(12, '\0');  // the normal, not read
    for (const int v : f) out.append(reinterpret_cast<const char*>(corner(v).data()), 12);
    out.append(2, '\0');
  }
  return out;
}

}  // namespace cgrasp::test
