// check_image_header (host/src/io/image.cpp): the formats read, and headers that declare more
// pixels than an input image may have, refused before OpenCV allocates them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "inklearn/core/errors.hpp"
#include "io/image.hpp"
#include "pipelines/character/character.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using inklearn::host::check_image_header;
using inklearn::host::load_gray_image;

namespace {

fs::path write(const std::string& name, const std::string& bytes) {
  const fs::path dir = inklearn::test::scratch("image_header");
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

std::string le32(std::uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xffu);
  return s;
}

std::string le16(std::uint32_t v) { return le32(v).substr(0, 2); }

// A TIFF header and one directory of SHORT/LONG entries {tag, value}.
std::string tiff(std::initializer_list<std::pair<std::uint16_t, std::uint32_t>> entries) {
  std::string s = std::string("II*\0", 4) + le32(8) + le16(static_cast<std::uint32_t>(entries.size()));
  for (const auto& [tag, value] : entries) s += le16(tag) + le16(4) + le32(1) + le32(value);
  return s + le32(0);
}

}  // namespace

TEST_CASE("image header: PNG, JPEG, BMP, TIFF and PGM files are read") {
  const fs::path dir = inklearn::test::scratch("image_header_ok");
  fs::create_directories(dir);
  const cv::Mat gray(20, 30, CV_8U, cv::Scalar(200));
  for (const char* ext : {"png", "jpg", "bmp", "tiff", "pgm"}) {
    const fs::path file = dir / (std::string("gray.") + ext);
    REQUIRE(cv::imwrite(file.string(), gray));
    const auto image = load_gray_image(file);
    CHECK(image.image.width == 30);
    CHECK(image.image.height == 20);
    CHECK_NOTHROW(inklearn::host::character::read_image(file));
  }
}

TEST_CASE("image header: a declared size over 2^26 pixels is refused before decoding, in every format read") {
  // The fuzz_image finding: a 50-byte BMP declaring 22788 x 41476 pixels of 24 bits made OpenCV
  // allocate 2.8 GB (under its own limit of 2^30 pixels) before it found the data missing.
  const std::string bmp = "BM" + le32(102) + le32(0) + le32(0) + le32(40) + le32(22788) + le32(41476) + le16(1) +
                          le16(24) + std::string(24, '\0');
  CHECK_THROWS_WITH(load_gray_image(write("huge.bmp", bmp)),
                    Contains("huge.bmp: the BMP header declares 22788 x 41476 pixels") && Contains("8192 x 8192"));
  const std::string top_down = "BM" + le32(102) + le32(0) + le32(0) + le32(40) + le32(30000) +
                               le32(static_cast<std::uint32_t>(-30000)) + le16(1) + le16(24) + std::string(24, '\0');
  CHECK_THROWS_WITH(load_gray_image(write("top-down.bmp", top_down)), Contains("declares 30000 x 30000 pixels"));
  const std::string jpeg =
      std::string("\xFF\xD8\xFF\xE0\x00\x04..\xFF\xC0\x00\x11\x08\x75\x30\x75\x30", 18) + std::string(12, '\0');
  CHECK_THROWS_WITH(load_gray_image(write("huge.jpg", jpeg)), Contains("the JPEG header declares 30000 x 30000"));
  CHECK_THROWS_WITH(inklearn::host::character::read_image(write("huge.tiff", tiff({{256, 30000}, {257, 30000}}))),
                    Contains("the TIFF header declares 30000 x 30000 pixels"));
  CHECK_THROWS_WITH(load_gray_image(write("tiles.tiff", tiff({{256, 8}, {257, 8}, {322, 65536}, {323, 65536}}))),
                    Contains("declares 65536 x 65536 pixels per tile"));
  CHECK_THROWS_WITH(load_gray_image(write("huge.pgm", "P5\n# a comment\n30000 30000\n255\n")),
                    Contains("the PBM/PGM/PPM header declares 30000 x 30000"));
}

TEST_CASE("image header: other formats are refused with the caller's words") {
  const fs::path gif = write("image.gif", "GIF89a" + std::string(16, '\x01'));
  CHECK_THROWS_WITH(load_gray_image(gif),
                    Contains("image.gif: not a readable image (not a PNG, JPEG, BMP, TIFF or PBM/PGM/PPM file"));
  CHECK_THROWS_WITH(inklearn::host::character::read_image(gif),
                    Contains("image.gif: cannot read the image (not a PNG"));
  CHECK_THROWS_WITH(check_image_header(write("long.pgm", "P5\n#" + std::string(5000, 'x') + "\n1 1\n255\n"), "bad"),
                    Contains("long.pgm: bad (its PBM/PGM/PPM header is longer than 4 KiB)"));
  CHECK_THROWS_WITH(check_image_header(write("garbage.jpg", "\xFF\xD8" + std::string(70000, 'x')), "bad"),
                    Contains("garbage.jpg: bad (over 64 KiB of bytes outside its JPEG segments)"));
  CHECK_NOTHROW(check_image_header(write("short.png", "\x89PNG"), "bad"));  // left to OpenCV, which fails too
}
