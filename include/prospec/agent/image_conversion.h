// A camera's image in the agent's frame format: 8-bit rgb, rows top-down, the agent's frame size.
// ROS-free (the assembler node hands it a sensor_msgs/Image's fields), torch-free header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace prospec::agent {

// What a driver sends: sensor_msgs/Image's fields, the bytes not copied.
struct ImageView {
  int width = 0, height = 0;
  std::string encoding;  // sensor_msgs/image_encodings names
  std::size_t step = 0;  // bytes per row (>= width * channels; rows may be padded)
  const uint8_t* data = nullptr;
  std::size_t size = 0;  // bytes at data
};

// The encodings convert_image() takes, in one line for error messages: "rgb8, bgr8, ...".
std::string supported_encodings();

// Converts `image` to rgb8 (mono8 repeated in the three channels, alpha dropped) and resizes it
// to width x height (bilinear with antialiasing, so a large camera image is averaged, not
// sampled; no resize when the sizes agree). Writes height * width * 3 bytes to *out and returns
// ""; on an unsupported encoding, a size the bytes do not hold or an empty image returns the
// one-line reason and leaves *out unchanged.
std::string convert_image(const ImageView& image, int width, int height, std::vector<uint8_t>* out);

}  // namespace prospec::agent
