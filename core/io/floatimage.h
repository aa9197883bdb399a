#pragma once
// Float image files (CONTRACT §3): .exr (OpenEXR, 32-bit float R, G, B and A where asked) and
// .pfm (portable float map, RGB), holding the pixel means before clamping and encoding — the
// linear radiance a compositor wants. An .exr also records what --merge needs to combine the
// parts of a render split over machines (CONTRACT §5): the paths it holds, the first of them,
// the cells of the pixel's sequence, the scene's fingerprint and output encoding.
#include "core/io/error.h"
#include "core/model/scene.h"

#include <string>
#include <vector>

namespace core {

/// Linear pixel values, row-major, top row first, `channels` (3: RGB, 4: RGBA) floats a pixel.
struct FloatImage
{
    int width = 0;
    int height = 0;
    int channels = 3;
    std::vector<float> data;
};

/// What an .exr records besides its pixels (header attributes "phong.samples", …).
struct FloatImageInfo
{
    int samples = 0;      ///< paths (or samples) per pixel in the file
    int firstSample = 0;  ///< the first path of each pixel's sequence it holds
    int strata = 0;       ///< the cells the pixel's sequence is stratified over
    std::string scene;    ///< the scene's fingerprint (sceneFingerprint)
    Encoding encoding = Encoding::Direct;
    bool operator==(const FloatImageInfo &) const = default;
};

/// The extension of `path`'s file name in lower case, without the dot ("" when it has none).
std::string lowerExtension(const std::string &path);
/// Whether `path` names a float image format by its extension (.exr or .pfm, any case).
bool isFloatImagePath(const std::string &path);
/// Writes `image` as .exr or .pfm (by the extension) atomically. A .pfm holds RGB only (an
/// RGBA image's alpha is dropped) and no info.
Result<void> writeFloatImageFile(const FloatImage &image, const std::string &path, const FloatImageInfo &info);
/// Reads an .exr written by writeFloatImageFile: its R, G, B (and A when present) and info.
Result<FloatImage> readExrFile(const std::string &path, FloatImageInfo &info);
/// Reads a .pfm (RGB or grey, either byte order) as RGB.
Result<FloatImage> readPfmFile(const std::string &path);

/// A fingerprint of what a render's pixels depend on: the scene as written (writeScene) and the
/// image size, as 16 hex digits (FNV-1a 64).
std::string sceneFingerprint(const Scene &scene, int width, int height);

}  // namespace core
