#pragma once
// Test helper: decode a PNG with libpng and measure whether it shows anything.
#include <png.h>

#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

namespace lpvfe::testing {

struct PngStats {
  bool decoded = false;
  std::string error;
  unsigned width = 0, height = 0;
  std::size_t distinct_colours = 0;
  double non_background_fraction = 0.0;  // pixels that differ from the top-left (background) pixel
};

inline PngStats pngStats(const std::string& path) {
  PngStats stats;
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
    stats.error = image.message;
    return stats;
  }
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) == 0) {
    stats.error = image.message;
    png_image_free(&image);
    return stats;
  }
  stats.decoded = true;
  stats.width = image.width;
  stats.height = image.height;
  std::set<std::uint32_t> colours;
  std::size_t different = 0;
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
  std::uint32_t background = 0;
  std::memcpy(&background, pixels.data(), 4);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t rgba = 0;
    std::memcpy(&rgba, pixels.data() + 4 * i, 4);
    colours.insert(rgba);
    if (rgba != background) ++different;
  }
  stats.distinct_colours = colours.size();
  stats.non_background_fraction = count ? static_cast<double>(different) / static_cast<double>(count) : 0.0;
  return stats;
}

// "Not blank": a plot with axes, text and curves in several colours.
inline bool looksLikeAPlot(const PngStats& s) {
  return s.decoded && s.width >= 200 && s.height >= 150 && s.distinct_colours > 8 && s.non_background_fraction > 0.01;
}

}  // namespace lpvfe::testing
