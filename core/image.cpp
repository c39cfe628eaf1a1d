#include "core/image.hpp"

#include "core/output_file.hpp"

#include <cstdio>
#include <vector>

#include <stb_image_write.h>

namespace falconry {

Status write_png(const std::filesystem::path& path, const Image& image) {
  // encoded in memory, then written and closed with every error seen (stb's
  // own file writer does not report a short write: a full disk went unsaid)
  std::vector<unsigned char> png;
  const auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(context);
    const auto* bytes = static_cast<const unsigned char*>(data);
    out->insert(out->end(), bytes, bytes + size);
  };
  if (!stbi_write_png_to_func(append, &png, image.width, image.height, 3, image.rgb.data(), image.width * 3) ||
      png.empty())
    return Status::error("cannot encode '" + path.string() + "' as PNG");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return Status::error("cannot write '" + path.string() + "': a folder has that name; move it or choose another --out");
  std::FILE* f = nullptr;
  {
    const OutputTarget target(path);
    if (!target.status()) return target.status();
    f = std::fopen(path.string().c_str(), "wb");
  }
  if (!f) return Status::error("cannot write '" + path.string() + "': check that its folder exists and is writable");
  const bool wrote = std::fwrite(png.data(), 1, png.size(), f) == png.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    // a cut PNG still opens as a picture: none is better than half of one
    std::filesystem::remove(path, ec);
    return Status::error("writing '" + path.string() + "' failed (is the disk full?); the partial file was removed");
  }
  return Status::ok();
}

}  // namespace falconry
