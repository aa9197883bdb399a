#pragma once
// Texture maps of CONTRACT §6 read from files: PNG and JPEG through the project's one image
// decoder (stb_image, core/io/imageio.cpp), every hostile file one Error. A scene's maps are
// read in one place, loadSceneTextures, called by readSceneFile.
#include "core/io/error.h"
#include "core/io/modelimport.h"
#include "core/model/scene.h"
#include "core/model/texture.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace core {

/// Largest texture file read (bytes); larger files are refused before they are read.
inline constexpr std::size_t kMaxTextureFileBytes = 256u * 1024u * 1024u;

/// Decodes PNG or JPEG bytes into a texture (alpha dropped). The header's size is checked
/// against core::imageSizeAllowed (the project's one image-size limit: at most 8192² texels,
/// 192 MiB decoded) before any pixel is decoded, so a lying header allocates nothing; a
/// truncated or corrupt file is an Error. `label` names the source in the Error.
Result<Texture> decodeTexture(std::string_view bytes, const std::string &label);
/// Reads and decodes the texture file at `path` (readFileBytes's checks: a control character in
/// the path, missing, a directory, a FIFO, empty, larger than kMaxTextureFileBytes).
Result<TextureHandle> readTextureFile(const std::string &path);

/// Reads every map of `scene`'s materials that is given and not loaded yet, each path resolved
/// against `folder` (core::resolveInFolder). The first map that cannot be read gives
/// Error{sceneLabel, "objects[i].material.kdMap", "cannot read the texture PATH: REASON"};
/// the scene is then left as it was (no map of it is changed). Maps naming the same resolved
/// file share one texture.
/// A map "*N" (an image embedded in the object's model, core::mapTexture) is left for the
/// renderers to find in the model's mesh; on an object that is not a model it is an Error.
Result<void> loadSceneTextures(Scene &scene, const std::string &folder, const std::string &sceneLabel = "");

/// The textures of a model just read (importModelIsolated calls it in the caller's process):
/// each embedded image decoded into mesh.embeddedTextures (null for one that cannot be), each
/// material's "*N" map given its image and each file map read. A model's map that cannot be
/// read (a texture file its author did not ship, an undecodable image) is dropped from the
/// material, so the model imports as before without it.
void loadModelTextures(ImportedModel &model);

}  // namespace core
