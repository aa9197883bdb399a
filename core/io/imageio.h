#pragma once
// Image files without Qt: PNG and JPEG (stb_image_write), written atomically.
#include "core/io/error.h"
#include "core/model/image.h"

#include <string>

namespace core {

/// Writes the image, format by extension (.png, .jpg/.jpeg); 8-bit per CONTRACT §1
/// (floor(255·v + 0.5)). PNG keeps alpha. Atomic: no partial file on failure.
Result<void> writeImageFile(const Image &image, const std::string &path);
/// Reads a PNG/JPEG into an Image (values = 8-bit / 255). For tests and golden images.
Result<Image> readImageFile(const std::string &path);

}  // namespace core
