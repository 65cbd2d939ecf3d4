// The one translation unit with stb_image_write's implementation (static functions: no
// clash with Debian's libstb.so or another copy).
#include <cstdint>
#include <vector>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>

#include "otl/report/bev.hpp"

namespace otl::report {

namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

bool encode_png_rgb(const std::uint8_t* rgb, std::uint32_t width, std::uint32_t height, std::vector<std::uint8_t>& out) {
  out.clear();
  if (rgb == nullptr || width == 0 || height == 0 || width > 65535U || height > 65535U) return false;
  const int w = static_cast<int>(width);
  return stbi_write_png_to_func(&append_bytes, &out, w, static_cast<int>(height), 3, rgb, 3 * w) != 0 && !out.empty();
}

}  // namespace otl::report
