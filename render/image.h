// An RGBA8 image in memory (rows top to bottom) and PNG files through osgDB's png plugin.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace acumen::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, row 0 is the top row

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0) {}
  bool empty() const { return width <= 0 || height <= 0; }
  uint8_t* pixel(int x, int y) { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
  const uint8_t* pixel(int x, int y) const {
    return &rgba[(static_cast<size_t>(y) * width + x) * 4];
  }
};

// Both return false and set *error (when given) on failure. Parent folders are not created.
bool writePng(const Image& img, const std::string& path, std::string* error = nullptr);
bool readPng(const std::string& path, Image& out, std::string* error = nullptr);

}  // namespace acumen::render
