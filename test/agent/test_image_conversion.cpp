// convert_image: each supported encoding to rgb8, padded rows, resizing that averages, and the
// one-line refusals (unsupported encoding, short rows or data, empty image).
#include "prospec/agent/image_conversion.h"

#include <gtest/gtest.h>

#include <vector>

namespace prospec::agent {
namespace {

ImageView view(const std::vector<uint8_t>& bytes, int w, int h, const char* encoding,
               std::size_t step) {
  return {w, h, encoding, step, bytes.data(), bytes.size()};
}

TEST(ImageConversionTest, EachEncodingBecomesRgbWithPaddedRowsSkipped) {
  // 2 x 1 pixels: red-ish then blue-ish, one padding byte per row.
  const std::vector<uint8_t> bgr = {30, 20, 10, 60, 50, 40, 0xEE};
  std::vector<uint8_t> out;
  ASSERT_EQ(convert_image(view(bgr, 2, 1, "bgr8", 7), 2, 1, &out), "");
  EXPECT_EQ(out, (std::vector<uint8_t>{10, 20, 30, 40, 50, 60}));
  const std::vector<uint8_t> rgba = {10, 20, 30, 255, 40, 50, 60, 255};
  ASSERT_EQ(convert_image(view(rgba, 2, 1, "rgba8", 8), 2, 1, &out), "");
  EXPECT_EQ(out, (std::vector<uint8_t>{10, 20, 30, 40, 50, 60}));
  const std::vector<uint8_t> bgra = {30, 20, 10, 0, 60, 50, 40, 0};
  ASSERT_EQ(convert_image(view(bgra, 2, 1, "bgra8", 8), 2, 1, &out), "");
  EXPECT_EQ(out, (std::vector<uint8_t>{10, 20, 30, 40, 50, 60}));
  const std::vector<uint8_t> mono = {7, 9, 0xEE, 11, 13, 0xEE};  // 2 x 2, step 3
  ASSERT_EQ(convert_image(view(mono, 2, 2, "mono8", 3), 2, 2, &out), "");
  EXPECT_EQ(out, (std::vector<uint8_t>{7, 7, 7, 9, 9, 9, 11, 11, 11, 13, 13, 13}));
  const std::vector<uint8_t> rgb = {1, 2, 3, 4, 5, 6};
  ASSERT_EQ(convert_image(view(rgb, 2, 1, "rgb8", 6), 2, 1, &out), "");
  EXPECT_EQ(out, rgb);
}

TEST(ImageConversionTest, ResizingAveragesRegionsInsteadOfSamplingPixels) {
  // 160 x 120 mono: left half 0, right half 200, plus a one-pixel grid of 255 every 4th column
  // in the left half. Sampling every other pixel would keep or lose the whole grid; averaging
  // spreads it to about 255/4 over the left half.
  const int w = 160, h = 120;
  std::vector<uint8_t> mono(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) mono[y * w + x] = x >= w / 2 ? 200 : (x % 4 == 0 ? 255 : 0);
  std::vector<uint8_t> out;
  ASSERT_EQ(convert_image(view(mono, w, h, "mono8", w), 80, 60, &out), "");
  ASSERT_EQ(out.size(), 80u * 60u * 3u);
  const auto at = [&](int x, int y) { return static_cast<int>(out[(y * 80 + x) * 3]); };
  EXPECT_NEAR(at(70, 30), 200, 1) << "far from the edge, the right half keeps its value";
  double left = 0;
  for (int x = 4; x < 36; ++x) left += at(x, 30);
  EXPECT_NEAR(left / 32, 255.0 / 4, 4) << "the grid is averaged into the left half";
  EXPECT_EQ(out[(30 * 80 + 70) * 3 + 1], out[(30 * 80 + 70) * 3]) << "mono: equal channels";
}

TEST(ImageConversionTest, BadImagesAreRefusedInOneLineAndLeaveTheOutputAlone) {
  const std::vector<uint8_t> bytes(12, 1);
  std::vector<uint8_t> out = {42};
  for (const auto& image : {view(bytes, 2, 2, "16UC1", 4),  // unsupported
                            view(bytes, 2, 2, "rgb8", 5),   // step shorter than a row
                            view(bytes, 4, 2, "rgb8", 12),  // 24 bytes needed, 12 given
                            view(bytes, 0, 2, "rgb8", 6)}) {
    const std::string why = convert_image(image, 2, 2, &out);
    EXPECT_FALSE(why.empty()) << image.encoding;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
    EXPECT_EQ(out, (std::vector<uint8_t>{42}));
  }
  EXPECT_NE(convert_image(view(bytes, 2, 2, "16UC1", 4), 2, 2, &out).find("mono8"),
            std::string::npos)
      << "the refusal lists what is supported";
}

}  // namespace
}  // namespace prospec::agent
