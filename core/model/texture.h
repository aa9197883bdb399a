#pragma once
// Texture maps of CONTRACT §6 as plain data: an 8-bit RGB image (row 0 at the top, alpha
// dropped) shared by handle, and a material's map, the path as written in the scene file plus
// the decoded image. No Qt, no GL; decoding is core/io/textureio.h's, sampling
// core/model/texturelookup.h's.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace core {

/// A decoded texture: width·height texels of three 8-bit values (r, g, b), row-major, top row
/// first. Its size obeys the project's one image-size limit (core::imageSizeAllowed), so one
/// texture holds at most 3·8192² bytes (192 MiB).
struct Texture
{
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;
    const std::uint8_t *texel(int x, int y) const { return &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3]; }
    bool empty() const { return width <= 0 || height <= 0 || rgb.size() != std::size_t(width) * std::size_t(height) * 3; }
};

/// One decoded texture, shared by every scene value that names it (the document, its undo
/// steps, the renderers) and compared by identity: the GL renderer keys its texture objects by it.
using TextureHandle = std::shared_ptr<const Texture>;

/// A material's kdMap or ksMap: `path` as the scene file writes it (relative to the scene
/// file's folder, or absolute; "" = no map, T = 1) and the image read from it (null until a
/// loader has read it: core::loadSceneTextures). Two maps are equal when their paths are: the
/// image is what the path names, a cache of it, so a scene read back from its text equals the
/// scene that was written.
struct TextureMap
{
    TextureMap() = default;
    explicit TextureMap(std::string p, TextureHandle t = {}) : path(std::move(p)), texture(std::move(t)) { }
    std::string path;
    TextureHandle texture;
    bool empty() const { return path.empty(); }
    /// The map is given and its image was read.
    bool loaded() const { return !path.empty() && texture && !texture->empty(); }
    bool operator==(const TextureMap &o) const { return path == o.path; }
};

}  // namespace core
