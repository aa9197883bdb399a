#pragma once
// Image files without Qt: PNG (our encoder over zlib) and JPEG (stb_image_write), written
// atomically; reading through stb_image.
#include "core/io/error.h"
#include "core/model/image.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace core {

/// Writes the image, format by extension (.png, .jpg/.jpeg); 8-bit per CONTRACT §1
/// (floor(255·v + 0.5)). PNG keeps alpha. Atomic: no partial file on failure.
Result<void> writeImageFile(const Image &image, const std::string &path);
/// The same file from 8-bit pixels (the bytes writeImageFile(Image) writes for the image whose
/// toRgba8() they are). A PNG is filtered in place and deflated straight into the one buffer
/// of the file, so `image` is consumed.
Result<void> writeImageFile(Rgba8Image &&image, const std::string &path);
/// The bytes of an encoded file (`size` of them at `bytes`).
struct EncodedImage
{
    std::unique_ptr<std::uint8_t[]> bytes;
    std::size_t size = 0;
    std::string_view view() const { return {reinterpret_cast<const char *>(bytes.get()), size}; }
};

/// The PNG file of `image` (RGBA, 8 bits, one IDAT chunk; row filters chosen per row by the
/// least sum of |filtered byte| among None, Sub, Up, Average, Paeth; zlib level 1): what
/// writeImageFile writes. Rows are filtered in bands and, above 256 KiB of them, deflated in
/// pieces on TBB's workers and joined into one zlib stream; the bytes depend on the image
/// only, not on the threads. Consumes the pixels (filtered in place); size 0 when zlib fails.
EncodedImage encodePng(Rgba8Image &&image);
/// Reads a PNG/JPEG into an Image (values = 8-bit / 255). For tests and golden images.
Result<Image> readImageFile(const std::string &path);

}  // namespace core
