#include "png_encoding.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>

#include "lcl/core/exceptions.hpp"

namespace lcl::eval::detail {
namespace {

struct PngSink {
  std::vector<unsigned char>* bytes;
  std::string error;
  std::string warnings;  // libpng says why in a warning, then fails with "Invalid IHDR data"
};

// libpng calls these from its C frames: no exception may leave them, and a longjmp
// (png_error, png_longjmp) must not leave a catch handler, so each one ends its handler first.

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  bool appended = false;
  try {
    sink->bytes->insert(sink->bytes->end(), data, data + length);
    appended = true;
  } catch (...) {
  }
  if (!appended) png_error(png, "out of memory");
}

void flushNothing(png_structp) {}

// libpng's errors end in a longjmp back to encodeRows; the message is kept for the Error
// thrown there.
void keepErrorAndJump(png_structp png, png_const_charp message) {
  try {
    static_cast<PngSink*>(png_get_error_ptr(png))->error = message;
  } catch (...) {
  }
  png_longjmp(png, 1);
}

void keepWarning(png_structp png, png_const_charp message) {
  try {
    std::string& warnings = static_cast<PngSink*>(png_get_error_ptr(png))->warnings;
    warnings += (warnings.empty() ? "" : "; ") + std::string(message);
  } catch (...) {  // a warning lost to a failed allocation: the encoding goes on
  }
}

/// False if libpng reported an error. Nothing with a destructor lives in this frame, which the
/// longjmp leaves.
bool encodeRows(png_structp png, png_infop info, int width, int height, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // Plots are mostly flat colour: the left neighbour predicts a pixel, and runs compress well.
  // Encoding took 12 % of a kitti00_sgloc fuse with libpng's adaptive filters at level 1, 4.7 %
  // so (perf; the PNG is 191 KB, cv::imencode's was 143 KB).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);
  png_write_info(png, info);
  png_set_bgr(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

std::vector<unsigned char> encodeBgrPng(const unsigned char* pixels, int width, int height,
                                        std::size_t row_stride, const std::string& what) {
  if (width <= 0 || height <= 0) {
    throw InvalidArgument(what + ": PNG of " + std::to_string(width) + " x " +
                          std::to_string(height) + " pixels");
  }
  std::vector<unsigned char> bytes;
  PngSink sink{&bytes, {}, {}};
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    rows[r] = const_cast<png_bytep>(pixels + r * row_stride);  // libpng only reads them
  }
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, keepErrorAndJump, keepWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error(what + ": libpng could not start (out of memory)");
  }
  png_set_write_fn(png, &sink, appendBytes, flushNothing);
  const bool written = encodeRows(png, info, width, height, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!written) {
    throw Error(what + ": PNG encoding failed: " + sink.error +
                (sink.warnings.empty() ? "" : " (" + sink.warnings + ")"));
  }
  return bytes;
}

}  // namespace lcl::eval::detail
