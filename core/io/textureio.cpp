#include "core/io/textureio.h"

#include "core/io/jsonsupport.h"
#include "core/io/scenemeshes.h"
#include "core/model/texturelookup.h"

#include <map>
#include <new>
#include <utility>
#include <vector>

namespace core {

Result<TextureHandle> readTextureFile(const std::string &path)
{
    Result<std::string> bytes = jsonio::readFileBytes(path, kMaxTextureFileBytes);
    if (!bytes)
        return bytes.error();
    try {
        Result<Texture> t = decodeTexture(bytes.value(), path);
        if (!t)
            return t.error();
        return TextureHandle(std::make_shared<const Texture>(std::move(t).value()));
    } catch (const std::bad_alloc &) {
        return Error {path, "", "not enough memory to decode the texture"};
    }
}

Result<void> loadSceneTextures(Scene &scene, const std::string &folder, const std::string &sceneLabel)
{
    // Read everything first and change the scene only when every map was read.
    std::map<std::string, TextureHandle> byPath;
    struct Pending
    {
        TextureMap *map;
        TextureHandle texture;
    };
    std::vector<Pending> pending;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        Material &m = scene.objects[i].material;
        for (auto [map, key] : {std::pair {&m.kdMap, "kdMap"}, std::pair {&m.ksMap, "ksMap"}}) {
            if (map->empty() || map->loaded())
                continue;
            std::size_t embedded = 0;
            if (embeddedImageIndex(map->path, embedded)) {
                if (scene.objects[i].geometry.kind == GeometryKind::File)
                    continue;  // the model's image: the renderers find it in the mesh
                return Error {sceneLabel, "objects[" + std::to_string(i) + "].material." + key,
                              "\"" + map->path + "\" names an image embedded in a model, but the object is a builtin"};
            }
            const std::string path = resolveInFolder(folder, map->path);
            auto found = byPath.find(path);
            if (found == byPath.end()) {
                Result<TextureHandle> t = readTextureFile(path);
                if (!t) {
                    const Error &e = t.error();
                    std::string reason = "cannot read the texture " + map->path;
                    if (!e.where.empty())
                        reason += " (" + e.where + ")";
                    return Error {sceneLabel, "objects[" + std::to_string(i) + "].material." + key,
                                  reason + ": " + e.reason};
                }
                found = byPath.emplace(path, t.value()).first;
            }
            pending.push_back({map, found->second});
        }
    }
    for (Pending &p : pending)
        p.map->texture = std::move(p.texture);
    return {};
}

void loadModelTextures(ImportedModel &model)
{
    model.mesh.embeddedTextures.clear();
    for (size_t i = 0; i < model.embeddedImages.size(); ++i) {
        TextureHandle t;
        if (!model.embeddedImages[i].empty()) {
            try {
                Result<Texture> decoded = decodeTexture(model.embeddedImages[i], "*" + std::to_string(i));
                if (decoded)
                    t = std::make_shared<const Texture>(std::move(decoded).value());
            } catch (const std::bad_alloc &) {
            }
        }
        model.mesh.embeddedTextures.push_back(std::move(t));
    }
    model.embeddedImages.clear();
    std::map<std::string, TextureHandle> byPath;
    for (Material &m : model.materials)
        for (TextureMap *map : {&m.kdMap, &m.ksMap}) {
            if (map->empty())
                continue;
            std::size_t embedded = 0;
            if (embeddedImageIndex(map->path, embedded)) {
                map->texture = embedded < model.mesh.embeddedTextures.size() ? model.mesh.embeddedTextures[embedded]
                                                                              : nullptr;
            } else {
                auto found = byPath.find(map->path);
                if (found == byPath.end()) {
                    Result<TextureHandle> t = readTextureFile(map->path);
                    found = byPath.emplace(map->path, t ? t.value() : nullptr).first;
                }
                map->texture = found->second;
            }
            if (!map->loaded())
                *map = TextureMap();  // the model imports without the map it cannot show
        }
}

}  // namespace core
