#include "core/io/presetio.h"

#include "core/io/jsonsupport.h"
#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"
#include "core/io/textureio.h"

#include <filesystem>

namespace core {

using namespace jsonio;

namespace {

constexpr int kPresetVersion = 1;
constexpr const char *kMaterialFormat = "phong-material";
constexpr const char *kLightsFormat = "phong-lights";

/// Parses `text`, checks the header and hands the root object to `read`; every failure becomes
/// an Error carrying `fileLabel`.
template<typename T, typename Read>
Result<T> parsePreset(const std::string &text, const std::string &fileLabel, const char *format,
                      const JsonSchema &schema, Read read)
{
    const HeaderRule header {format, kPresetVersion};
    Result<Json> root = parseJsonText(text, fileLabel, &schema, &header);
    if (!root)
        return root.error();
    try {
        const Json &j = root.value();
        if (!j.is_object())
            throw JsonReadError {"", "the top level must be a JSON object"};
        checkHeader(j, format, kPresetVersion);
        return T(read(j));
    } catch (const JsonReadError &e) {
        return Error {fileLabel, e.where, e.reason};
    }
}

template<typename Validate>
Result<void> savePreset(const std::string &path, const std::string &bytes, Validate validate)
{
    try {
        validate();
    } catch (const JsonReadError &e) {
        return Error {path, e.where, "not saved: " + e.reason};
    }
    return writeFileAtomically(path, bytes);
}

OrderedJson header(const char *format)
{
    OrderedJson doc = OrderedJson::object();
    doc["format"] = format;
    doc["version"] = kPresetVersion;
    return doc;
}

}  // namespace

Result<Material> parseMaterialPreset(const std::string &text, const std::string &fileLabel)
{
    return parsePreset<Material>(text, fileLabel, kMaterialFormat, materialPresetSchema(), [](const Json &j) {
        return readMaterial(required(j, "material", ""), "material");
    });
}

std::string writeMaterialPreset(const Material &material)
{
    OrderedJson doc = header(kMaterialFormat);
    doc["material"] = materialJson(material);
    return dumpDocument(doc);
}

Result<Material> readMaterialPresetFile(const std::string &path)
{
    Result<std::string> text = readTextFile(path, kMaxPresetFileBytes);
    if (!text)
        return text.error();
    Result<Material> material = parseMaterialPreset(text.value(), path);
    if (!material)
        return material;
    // CONTRACT §6: the preset's maps, relative to its own folder, read as a scene's are (one
    // object of a scene in that folder), and left absolute so that any scene can use them.
    Scene holder;
    holder.objects.resize(1);
    holder.objects[0].material = material.value();
    const std::string folder = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
    for (TextureMap *map : {&holder.objects[0].material.kdMap, &holder.objects[0].material.ksMap})
        if (!map->empty())
            map->path = resolveInFolder(folder, map->path);
    if (Result<void> maps = loadSceneTextures(holder, folder, path); !maps) {
        Error e = maps.error();
        e.where = e.where.substr(e.where.find("material"));  // "material.kdMap", as the file has it
        return e;
    }
    return holder.objects[0].material;
}

Result<void> saveMaterialPresetFile(const Material &material, const std::string &path)
{
    return savePreset(path, writeMaterialPreset(material),
                      [&] { check(materialProblem(material), "material"); });
}

Result<std::vector<Light>> parseLightRigPreset(const std::string &text, const std::string &fileLabel)
{
    return parsePreset<std::vector<Light>>(
        text, fileLabel, kLightsFormat, lightRigPresetSchema(),
        [](const Json &j) { return readLights(required(j, "lights", ""), "lights"); });
}

std::string writeLightRigPreset(const std::vector<Light> &lights)
{
    OrderedJson doc = header(kLightsFormat);
    OrderedJson arr = OrderedJson::array();
    for (const Light &l : lights)
        arr.push_back(lightJson(l));
    doc["lights"] = std::move(arr);
    return dumpDocument(doc);
}

Result<std::vector<Light>> readLightRigPresetFile(const std::string &path)
{
    Result<std::string> text = readTextFile(path, kMaxPresetFileBytes);
    if (!text)
        return text.error();
    return parseLightRigPreset(text.value(), path);
}

Result<void> saveLightRigPresetFile(const std::vector<Light> &lights, const std::string &path)
{
    return savePreset(path, writeLightRigPreset(lights), [&] {
        const JsonPath lightsPath("lights");
        for (size_t i = 0; i < lights.size(); ++i)
            check(lightProblem(lights[i]), lightsPath.index(i));
    });
}

}  // namespace core
