#include "render/image.h"

#include <cstring>

#include <osg/Image>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

namespace acumen::render {

namespace {
void setError(std::string* error, std::string m) {
  if (error) *error = std::move(m);
}
}  // namespace

// osg::Image keeps row 0 at the bottom (OpenGL's convention) and the png plugin writes and
// reads in that convention, so rows are flipped on the way in and out.
bool writePng(const Image& img, const std::string& path, std::string* error) {
  if (img.empty()) {
    setError(error, "cannot write an empty image to " + path);
    return false;
  }
  osg::ref_ptr<osg::Image> o = new osg::Image;
  o->allocateImage(img.width, img.height, 1, GL_RGBA, GL_UNSIGNED_BYTE);
  const size_t row = static_cast<size_t>(img.width) * 4;
  for (int y = 0; y < img.height; ++y)
    std::memcpy(o->data(0, img.height - 1 - y), img.rgba.data() + y * row, row);
  if (!osgDB::writeImageFile(*o, path)) {
    setError(error, "cannot write PNG file " + path);
    return false;
  }
  return true;
}

bool readPng(const std::string& path, Image& out, std::string* error) {
  osg::ref_ptr<osg::Image> o = osgDB::readRefImageFile(path);
  if (!o || o->s() <= 0 || o->t() <= 0) {
    setError(error, "cannot read PNG file " + path);
    return false;
  }
  out = Image(o->s(), o->t());
  const GLenum fmt = o->getPixelFormat();
  if (o->getDataType() != GL_UNSIGNED_BYTE ||
      (fmt != GL_RGBA && fmt != GL_RGB && fmt != GL_LUMINANCE && fmt != GL_LUMINANCE_ALPHA)) {
    setError(error, "unsupported pixel format in " + path);
    return false;
  }
  const int comps = fmt == GL_RGBA ? 4 : fmt == GL_RGB ? 3 : fmt == GL_LUMINANCE_ALPHA ? 2 : 1;
  for (int y = 0; y < out.height; ++y) {
    const unsigned char* src = o->data(0, out.height - 1 - y);
    for (int x = 0; x < out.width; ++x) {
      const unsigned char* p = src + x * comps;
      uint8_t* d = out.pixel(x, y);
      if (comps >= 3) {
        d[0] = p[0], d[1] = p[1], d[2] = p[2];
        d[3] = comps == 4 ? p[3] : 255;
      } else {
        d[0] = d[1] = d[2] = p[0];
        d[3] = comps == 2 ? p[1] : 255;
      }
    }
  }
  return true;
}

}  // namespace acumen::render
