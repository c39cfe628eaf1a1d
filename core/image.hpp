// An RGB image in memory and its PNG file: what plots, headless frames and
// screenshots are written as.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/status.hpp"

namespace falconry {

using Rgb = std::array<std::uint8_t, 3>;

// row-major from the top left
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  Rgb at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Status write_png(const std::filesystem::path& path, const Image& image);

}  // namespace falconry
