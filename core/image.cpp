#include "core/image.hpp"

#include <stb_image_write.h>

namespace falconry {

Status write_png(const std::filesystem::path& path, const Image& image) {
  if (!stbi_write_png(path.string().c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3)) {
    return Status::error("cannot write '" + path.string() + "'");
  }
  return Status::ok();
}

}  // namespace falconry
