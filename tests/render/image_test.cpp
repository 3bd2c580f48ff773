// Images and PNG files: flipping OSMesa's bottom-up rows, a byte-exact round trip through libpng,
// deterministic encoding, and writing that never leaves a partial file.
#include "render/image.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace graspctl::render {
namespace {

namespace fs = std::filesystem;

// a fresh temporary directory, removed with its contents
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("graspctl-render-" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

Image random_image(int w, int h, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      image.set_pixel(x, y,
                      {static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                       static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng))});
    }
  }
  return image;
}

TEST(Image, FromBottomUpPutsTheLastRowOnTop) {
  // three rows of one pixel each, bottom-up: red (bottom), green, blue (top)
  const std::uint8_t rows[] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255};
  const Image image = Image::from_bottom_up(1, 3, rows);
  EXPECT_EQ(image.pixel(0, 0), (Rgba8{0, 0, 255, 255}));
  EXPECT_EQ(image.pixel(0, 1), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(image.pixel(0, 2), (Rgba8{255, 0, 0, 255}));
}

TEST(Image, RefusesBadSizesAndPixels) {
  EXPECT_THROW(Image(0, 10), RenderError);
  EXPECT_THROW(Image(10, -1), RenderError);
  Image image(4, 4);
  EXPECT_THROW(image.pixel(4, 0), RenderError);
  EXPECT_THROW(image.pixel(0, -1), RenderError);
  EXPECT_THROW(image.set_pixel(-1, 0, {}), RenderError);
}

TEST(Png, RoundTripIsExactForRandomImages) {
  TempDir dir;
  std::mt19937 sizes(42);
  std::uniform_int_distribution<int> side(1, 70);
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Image image = random_image(side(sizes), side(sizes), seed);
    const fs::path file = dir.path() / "round.png";
    write_png(image, file);
    const Image back = read_png(file);
    ASSERT_EQ(back.width(), image.width());
    ASSERT_EQ(back.height(), image.height());
    EXPECT_EQ(back.bytes(), image.bytes()) << "seed " << seed;
  }
}

TEST(Png, SameImageGivesSameBytes) {
  const Image image = random_image(33, 17, 7);
  EXPECT_EQ(encode_png(image), encode_png(image));
  const Image other = random_image(33, 17, 8);
  EXPECT_NE(encode_png(image), encode_png(other));
  // the PNG signature
  const auto bytes = encode_png(image);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes[1], 'P');
  EXPECT_EQ(bytes[2], 'N');
  EXPECT_EQ(bytes[3], 'G');
}

TEST(Png, UnwritablePathThrowsAndLeavesNothing) {
  TempDir dir;
  const Image image = random_image(8, 8, 1);
  EXPECT_THROW(write_png(image, dir.path() / "missing" / "x.png"), Error);
  EXPECT_THROW(write_png(image, dir.path()), Error);  // a directory
  fs::create_directories(dir.path() / "ro");
  fs::permissions(dir.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  // root may write anyway; then the file must be complete
  try {
    write_png(image, dir.path() / "ro" / "x.png");
    EXPECT_EQ(read_png(dir.path() / "ro" / "x.png").bytes(), image.bytes());
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos) << e.what();
  }
  fs::permissions(dir.path() / "ro", fs::perms::owner_all);
  // nothing but the possible complete file is left in either directory
  int entries = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.path())) {
    if (entry.is_regular_file()) {
      ++entries;
      EXPECT_EQ(entry.path().filename(), "x.png");
    }
  }
  EXPECT_LE(entries, 1);
}

TEST(Png, WritingReplacesAnExistingFileWhole) {
  TempDir dir;
  const fs::path file = dir.path() / "map.png";
  write_png(random_image(50, 50, 1), file);
  const Image second = random_image(10, 10, 2);
  write_png(second, file);
  EXPECT_EQ(read_png(file).bytes(), second.bytes());
}

TEST(Png, ReadingGarbageThrowsNamingTheFile) {
  TempDir dir;
  const fs::path file = dir.path() / "garbage.png";
  std::ofstream(file) << "this is not a PNG file";
  try {
    read_png(file);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_png(dir.path() / "absent.png"), RenderError);
}

}  // namespace
}  // namespace graspctl::render
