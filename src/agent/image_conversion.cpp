#include "prospec/agent/image_conversion.h"

#include <torch/torch.h>

#include <array>
#include <cstring>

namespace prospec::agent {
namespace {

// Channels of each 8-bit encoding and where red, green and blue sit in a pixel.
struct Layout {
  const char* name;
  int channels;
  std::array<int, 3> rgb;
};
constexpr std::array<Layout, 5> kLayouts{{
    {"rgb8", 3, {0, 1, 2}},
    {"bgr8", 3, {2, 1, 0}},
    {"rgba8", 4, {0, 1, 2}},
    {"bgra8", 4, {2, 1, 0}},
    {"mono8", 1, {0, 0, 0}},
}};

const Layout* find_layout(const std::string& encoding) {
  for (const auto& layout : kLayouts)
    if (encoding == layout.name) return &layout;
  return nullptr;
}

}  // namespace

std::string supported_encodings() {
  std::string names;
  for (const auto& layout : kLayouts)
    names += (names.empty() ? "" : ", ") + std::string(layout.name);
  return names;
}

std::string convert_image(const ImageView& image, int width, int height,
                          std::vector<uint8_t>* out) {
  const Layout* layout = find_layout(image.encoding);
  if (!layout) {
    return "image encoding '" + image.encoding + "' is not supported (" + supported_encodings() +
           ")";
  }
  if (image.width <= 0 || image.height <= 0) {
    return "empty image (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")";
  }
  const std::size_t row = static_cast<std::size_t>(image.width) * layout->channels;
  if (image.step < row) {
    return "image step " + std::to_string(image.step) + " is shorter than a row of " +
           std::to_string(image.width) + " " + image.encoding + " pixels (" + std::to_string(row) +
           " bytes)";
  }
  const std::size_t need = image.step * (image.height - 1) + row;
  if (!image.data || image.size < need) {
    return "image of " + std::to_string(image.width) + "x" + std::to_string(image.height) + " " +
           image.encoding + " needs " + std::to_string(need) + " bytes, the message holds " +
           std::to_string(image.size);
  }
  // rgb8, packed rows, at the camera's size.
  std::vector<uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* src = image.data + image.step * y;
    uint8_t* dst = rgb.data() + static_cast<std::size_t>(y) * image.width * 3;
    if (layout->channels == 3 && layout->rgb[0] == 0) {
      std::memcpy(dst, src, row);
      continue;
    }
    for (int x = 0; x < image.width; ++x, src += layout->channels, dst += 3) {
      dst[0] = src[layout->rgb[0]];
      dst[1] = src[layout->rgb[1]];
      dst[2] = src[layout->rgb[2]];
    }
  }
  if (image.width == width && image.height == height) {
    *out = std::move(rgb);
    return "";
  }
  // Resizing is libtorch's (the agent links it anyway): H x W x 3 bytes -> 1 x 3 x H x W floats.
  torch::NoGradGuard no_grad;
  const auto in = torch::from_blob(rgb.data(), {image.height, image.width, 3}, torch::kUInt8)
                      .permute({2, 0, 1})
                      .unsqueeze(0)
                      .to(torch::kFloat32);
  namespace F = torch::nn::functional;
  const auto resized = F::interpolate(in, F::InterpolateFuncOptions()
                                              .size(std::vector<int64_t>{height, width})
                                              .mode(torch::kBilinear)
                                              .align_corners(false)
                                              .antialias(true));
  const auto bytes =
      resized.squeeze(0).permute({1, 2, 0}).round().clamp(0, 255).to(torch::kUInt8).contiguous();
  out->assign(bytes.data_ptr<uint8_t>(), bytes.data_ptr<uint8_t>() + bytes.numel());
  return "";
}

}  // namespace prospec::agent
