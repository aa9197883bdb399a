// The phong_assimp module: every Assimp call of the project (Assimp 5.2, Debian libassimp-dev),
// loaded at run time by core::importModel and its neighbours (core/io/modelimport.cpp) the first
// time a model file is read or a format is asked about. Nothing else links libassimp, so a
// program that reads no model never maps it (nor the draco, minizip … it brings). The checks
// before Assimp runs (file, size, per-format pre-checks) stay in modelimport.cpp; what is here
// runs Assimp, checks its scene and converts it (docs/models.md).
#include "core/io/assimpabi.h"

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/Logger.hpp>
#include <assimp/commonMetaData.h>
#include <assimp/ProgressHandler.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <vector>

namespace core {

namespace {

constexpr std::uint64_t kU64Max = std::numeric_limits<std::uint64_t>::max();

std::uint64_t satAdd(std::uint64_t a, std::uint64_t b)
{
    return b > kU64Max - a ? kU64Max : a + b;
}

Error importError(const std::string &path, const std::string &reason)
{
    return Error {path, "", reason};
}

// ---------------------------------------------------------------------------------------------
// Logging: Assimp's default logger is silent, but a process-wide logger is still installed so
// that nothing ever reaches stdout/stderr and so that errors an importer logs (and then
// carries on after, e.g. the OFF reader clamping an out-of-range index) can be turned into a
// failed import. Assimp runs on the calling thread, so a thread_local sink keeps concurrent
// imports apart.

thread_local std::vector<std::string> *t_loggedErrors = nullptr;

class CapturingLogger final : public Assimp::Logger
{
public:
    CapturingLogger() : Assimp::Logger(Assimp::Logger::NORMAL) { }
    bool attachStream(Assimp::LogStream *stream, unsigned int) override
    {
        delete stream;  // this logger prints nowhere, and owns what it is given
        return true;
    }
    bool detachStream(Assimp::LogStream *, unsigned int) override { return true; }

private:
    void OnDebug(const char *) override { }
    void OnVerboseDebug(const char *) override { }
    void OnInfo(const char *) override { }
    void OnWarn(const char *) override { }
    void OnError(const char *message) override
    {
        if (t_loggedErrors && t_loggedErrors->size() < 8)
            t_loggedErrors->emplace_back(message ? message : "");
    }
};

void installLogger()
{
    static std::once_flag once;
    std::call_once(once, [] { Assimp::DefaultLogger::set(new CapturingLogger); });
}

class ErrorCapture
{
public:
    ErrorCapture() { t_loggedErrors = &m_errors; }
    ~ErrorCapture() { t_loggedErrors = nullptr; }
    ErrorCapture(const ErrorCapture &) = delete;
    ErrorCapture &operator=(const ErrorCapture &) = delete;
    std::vector<std::string> &errors() { return m_errors; }

private:
    std::vector<std::string> m_errors;
};

// ---------------------------------------------------------------------------------------------
// Progress: Assimp's fractions mapped into the window of the current stage, never decreasing.
// Assimp 5.2.5 ignores the return value of Update() (checked: an import runs to the end when
// it returns false), so cancelling is honoured by us at each stage boundary.

class ProgressBridge final : public Assimp::ProgressHandler
{
public:
    explicit ProgressBridge(const std::function<bool(float)> &callback) : m_callback(callback) { }

    bool Update(float fraction) override
    {
        if (!(fraction >= 0.0f))  // -1 means "unknown"; NaN too
            fraction = 0.0f;
        return report(m_lo + std::min(fraction, 1.0f) * (m_hi - m_lo));
    }
    void UpdateFileRead(int step, int steps) override
    {
        Update(steps > 0 ? float(step) / float(steps) : 1.0f);
    }
    void UpdatePostProcess(int step, int steps) override
    {
        Update(steps > 0 ? float(step) / float(steps) : 1.0f);
    }

    void setWindow(float lo, float hi)
    {
        m_lo = lo;
        m_hi = hi;
    }
    /// Forwards `fraction` to the caller (clamped to be monotone); false once cancelled.
    bool report(float fraction)
    {
        if (m_cancelled)
            return false;
        if (!m_callback)
            return true;
        m_last = std::max(m_last, std::clamp(fraction, 0.0f, 1.0f));
        try {
            if (!m_callback(m_last))
                m_cancelled = true;
        } catch (...) {
            // Assimp forbids exceptions from a progress handler; a throwing callback cancels.
            m_cancelled = true;
        }
        return !m_cancelled;
    }
    bool cancelled() const { return m_cancelled; }

private:
    const std::function<bool(float)> &m_callback;
    float m_lo = 0.0f;
    float m_hi = 1.0f;
    float m_last = 0.0f;
    bool m_cancelled = false;
};

/// Keeps the Importer from deleting our stack-allocated handler: Assimp deletes the handler it
/// holds when destroyed, but a handler replaced by nullptr stays the caller's.
class HandlerGuard
{
public:
    HandlerGuard(Assimp::Importer &importer, ProgressBridge &bridge) : m_importer(importer)
    {
        m_importer.SetProgressHandler(&bridge);
    }
    ~HandlerGuard() { m_importer.SetProgressHandler(nullptr); }
    HandlerGuard(const HandlerGuard &) = delete;
    HandlerGuard &operator=(const HandlerGuard &) = delete;

private:
    Assimp::Importer &m_importer;
};

// ---------------------------------------------------------------------------------------------
// Checks on Assimp's scene.

std::uint64_t meshTriangles(const aiMesh &mesh)
{
    std::uint64_t n = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f)
        if (mesh.mFaces[f].mNumIndices >= 3)
            n += mesh.mFaces[f].mNumIndices - 2;
    return n;
}

/// Triangles once every node's meshes are instanced (what PreTransformVertices will make).
std::uint64_t instancedTriangles(const aiScene &scene)
{
    std::vector<std::uint64_t> perMesh(scene.mNumMeshes);
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
        perMesh[m] = scene.mMeshes[m] ? meshTriangles(*scene.mMeshes[m]) : 0;
    std::uint64_t total = 0;
    std::vector<const aiNode *> stack;
    std::unordered_set<const aiNode *> seen;  // a node graph with a cycle is counted once
    if (scene.mRootNode)
        stack.push_back(scene.mRootNode);
    while (!stack.empty()) {
        const aiNode *node = stack.back();
        stack.pop_back();
        if (!seen.insert(node).second)
            continue;
        for (unsigned k = 0; k < node->mNumMeshes; ++k)
            if (node->mMeshes[k] < scene.mNumMeshes)
                total = satAdd(total, perMesh[node->mMeshes[k]]);
        for (unsigned c = 0; c < node->mNumChildren; ++c)
            if (node->mChildren[c])
                stack.push_back(node->mChildren[c]);
    }
    return total;
}

std::uint64_t sceneTriangles(const aiScene &scene)
{
    std::uint64_t total = 0;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
        if (scene.mMeshes[m])
            total = satAdd(total, meshTriangles(*scene.mMeshes[m]));
    return total;
}

std::optional<std::string> findNonFinite(const aiScene &scene)
{
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh *mesh = scene.mMeshes[m];
        if (!mesh || !mesh->mVertices)
            continue;
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            const aiVector3D &p = mesh->mVertices[v];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                return "vertex " + std::to_string(v) + " of mesh " + std::to_string(m) +
                       " has a non-finite coordinate (NaN or infinity)";
        }
    }
    return std::nullopt;
}

Color colorOr(const aiMaterial &m, const char *key, unsigned type, unsigned index, Color fallback)
{
    aiColor3D c;
    if (m.Get(key, type, index, c) != AI_SUCCESS)
        return fallback;
    Color out {c.r, c.g, c.b};
    for (int i = 0; i < 3; ++i)
        out[i] = std::isfinite(out[i]) ? std::max(out[i], 0.0) : fallback[i];
    return out;
}

/// CONTRACT §6: the material's first texture of one of `types` as a map path: Assimp's "*N" for
/// an image embedded in the file (N its index in the scene's textures), else the file's path
/// resolved against the model's folder; "" for none.
std::string mapPath(const aiScene &scene, const aiMaterial &m, std::initializer_list<aiTextureType> types,
                    const std::string &modelFolder)
{
    for (const aiTextureType type : types) {
        aiString file;
        if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &file) != AI_SUCCESS || file.length == 0)
            continue;
        std::string s = file.C_Str();
        if (const aiTexture *embedded = scene.GetEmbeddedTexture(file.C_Str()))
            for (unsigned i = 0; i < scene.mNumTextures; ++i)
                if (scene.mTextures[i] == embedded)
                    return "*" + std::to_string(i);
        if (s.rfind("file://", 0) == 0)
            s.erase(0, 7);
        std::replace(s.begin(), s.end(), '\\', '/');
        const std::filesystem::path p(s);
        return (p.is_absolute() || modelFolder.empty() ? p : std::filesystem::path(modelFolder) / p)
            .lexically_normal()
            .string();
    }
    return {};
}

Material convertMaterial(const aiMaterial &m)
{
    Material out;
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS)
        out.name = name.C_Str();
    out.ka = colorOr(m, AI_MATKEY_COLOR_AMBIENT, out.ka);
    out.kd = colorOr(m, AI_MATKEY_COLOR_DIFFUSE, out.kd);
    out.ks = colorOr(m, AI_MATKEY_COLOR_SPECULAR, out.ks);
    float strength = 1.0f;
    if (m.Get(AI_MATKEY_SHININESS_STRENGTH, strength) == AI_SUCCESS && std::isfinite(strength) &&
        strength >= 0.0f)
        out.ks *= double(strength);  // Assimp: "scales the specular colour"
    float shininess = 0.0f;
    if (m.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess) && shininess >= 0.0f)
        out.shininess = shininess;
    return out;
}

bool isPlaceholderMaterial(const aiMaterial &m)
{
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) != AI_SUCCESS)
        return true;
    const std::string n = name.C_Str();
    return n.empty() || n == AI_DEFAULT_MATERIAL_NAME;
}

/// Makes every normal unit length: a missing, zero or non-finite one takes the normal of a
/// triangle that uses the vertex (or +Z for a vertex no triangle uses).
void repairNormals(Mesh &mesh)
{
    std::vector<char> bad(mesh.positions.size(), 0);
    size_t badCount = 0;
    for (size_t v = 0; v < mesh.normals.size(); ++v) {
        const glm::vec3 &n = mesh.normals[v];
        const float len = glm::length(n);
        if (!std::isfinite(len) || len < 1e-20f) {
            bad[v] = 1;
            ++badCount;
        } else {
            mesh.normals[v] = n / len;
        }
    }
    if (badCount == 0)
        return;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        glm::vec3 n =
            glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
        const float len = glm::length(n);
        if (!std::isfinite(len) || len <= 0.0f)
            continue;
        n /= len;
        for (std::uint32_t v : {a, b, c})
            if (bad[v] == 1) {
                mesh.normals[v] = n;
                bad[v] = 2;
            }
    }
    for (size_t v = 0; v < bad.size(); ++v)
        if (bad[v] == 1)
            mesh.normals[v] = glm::vec3(0.0f, 0.0f, 1.0f);
}

/// Marks the triangles that are degenerate at their mesh's own scale so that FindDegenerates,
/// whose absolute area test (PP_FD_CHECKAREA: below 10⁻⁶ square units) is off, removes them:
/// a triangle whose |(b − a) × (c − a)| (twice its area, in double from the float corners) is
/// at most (2⁻²⁴·D)², D the diagonal of the mesh's box — smaller than one step of a float at
/// the mesh's size in both directions, so no test of positions could tell it from a line. The
/// bound scales with the mesh, so a model scaled by 10⁻³ or 10³ keeps the same triangles.
/// Marking gives the triangle one vertex three times, which FindDegenerates removes exactly.
void markDegenerateTriangles(aiScene &scene)
{
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        aiMesh *mesh = scene.mMeshes[m];
        if (!mesh || !mesh->mVertices || mesh->mNumVertices == 0)
            continue;
        glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            const glm::dvec3 p(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z);
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const double cell = std::ldexp(glm::length(hi - lo), -24);
        const double limit = cell * cell;
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            aiFace &face = mesh->mFaces[f];
            if (face.mNumIndices != 3 || face.mIndices[0] >= mesh->mNumVertices ||
                face.mIndices[1] >= mesh->mNumVertices || face.mIndices[2] >= mesh->mNumVertices)
                continue;
            const auto at = [&](unsigned k) {
                const aiVector3D &p = mesh->mVertices[face.mIndices[k]];
                return glm::dvec3(p.x, p.y, p.z);
            };
            const glm::dvec3 a = at(0);
            if (glm::length(glm::cross(at(1) - a, at(2) - a)) <= limit)
                face.mIndices[1] = face.mIndices[2] = face.mIndices[0];
        }
    }
}

/// Gives every face corner of each mesh without normals a vertex of its own (Assimp's
/// "verbose" form), copying every per-vertex channel and the bone weights. GenSmoothNormals
/// writes a face's normal into its corners' vertices before it averages the faces within the
/// crease angle, so on a mesh whose faces share vertices (PLY, OFF: a cube of 8 corners) a
/// shared vertex would keep only the last face's normal. JoinIdenticalVertices, in the same
/// step, merges the corners whose position, normal and other channels agree back into one.
void giveCornersTheirOwnVertices(aiScene &scene)
{
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        aiMesh *mesh = scene.mMeshes[m];
        if (!mesh || mesh->mNormals || !mesh->mVertices || mesh->mNumAnimMeshes > 0)
            continue;
        std::uint64_t corners = 0;
        std::vector<char> used(mesh->mNumVertices, 0);
        bool shared = false;
        for (unsigned f = 0; f < mesh->mNumFaces; ++f)
            for (unsigned k = 0; k < mesh->mFaces[f].mNumIndices; ++k) {
                const unsigned i = mesh->mFaces[f].mIndices[k];
                if (i >= mesh->mNumVertices)
                    return;  // validation has run; never the case
                shared = shared || used[i];
                used[i] = 1;
                ++corners;
            }
        if (!shared || corners > std::numeric_limits<std::uint32_t>::max() / 2)
            continue;
        const unsigned n = unsigned(corners);
        std::vector<unsigned> source;  // new vertex -> old vertex
        source.reserve(n);
        for (unsigned f = 0; f < mesh->mNumFaces; ++f)
            for (unsigned k = 0; k < mesh->mFaces[f].mNumIndices; ++k) {
                source.push_back(mesh->mFaces[f].mIndices[k]);
                mesh->mFaces[f].mIndices[k] = unsigned(source.size() - 1);
            }
        const auto remap = [&](auto *&array) {
            if (!array)
                return;
            using T = std::remove_pointer_t<std::remove_reference_t<decltype(array)>>;
            T *out = new T[n];
            for (unsigned v = 0; v < n; ++v)
                out[v] = array[source[v]];
            delete[] array;
            array = out;
        };
        remap(mesh->mVertices);
        remap(mesh->mTangents);
        remap(mesh->mBitangents);
        for (auto *&colors : mesh->mColors)
            remap(colors);
        for (auto *&uvs : mesh->mTextureCoords)
            remap(uvs);
        if (mesh->mNumBones > 0) {
            std::vector<std::vector<unsigned>> copies(mesh->mNumVertices);
            for (unsigned v = 0; v < n; ++v)
                copies[source[v]].push_back(v);
            for (unsigned b = 0; b < mesh->mNumBones; ++b) {
                aiBone *bone = mesh->mBones[b];
                if (!bone || !bone->mWeights)
                    continue;
                std::vector<aiVertexWeight> weights;
                for (unsigned w = 0; w < bone->mNumWeights; ++w)
                    if (bone->mWeights[w].mVertexId < mesh->mNumVertices)
                        for (unsigned v : copies[bone->mWeights[w].mVertexId])
                            weights.emplace_back(v, bone->mWeights[w].mWeight);
                delete[] bone->mWeights;
                bone->mWeights = new aiVertexWeight[std::max<size_t>(weights.size(), 1)];
                std::copy(weights.begin(), weights.end(), bone->mWeights);
                bone->mNumWeights = unsigned(weights.size());
            }
        }
        mesh->mNumVertices = n;
    }
}

/// The file's up axis where it says one, else its format's convention (docs/models.md, "Up
/// axis"), for the positions as Assimp delivers them.
ModelUpAxis upAxisOf(const aiScene &scene, const std::string &path)
{
    std::string format;
    if (aiString name; scene.mMetaData && scene.mMetaData->Get(AI_METADATA_SOURCE_FORMAT, name))
        format = name.C_Str();
    std::string ext = path.substr(std::min(path.size(), path.find_last_of('.') + 1));
    if (path.find_last_of('.') == std::string::npos)
        ext.clear();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    const auto has = [&](const char *part) { return format.find(part) != std::string::npos; };
    if (has("glTF") || ext == "gltf" || ext == "glb")
        return {ModelAxis::PosY, true, "glTF: +Y by specification"};
    if (has("Collada") || ext == "dae")
        return {ModelAxis::PosY, true, "Collada up_axis, applied by Assimp's reader"};
    if (has("FBX") || ext == "fbx") {
        std::int32_t axis = 1, sign = 1;
        if (scene.mMetaData && scene.mMetaData->Get("UpAxis", axis) && axis >= 0 && axis <= 2) {
            if (!scene.mMetaData->Get("UpAxisSign", sign))
                sign = 1;
            static const ModelAxis kAxes[3][2] = {{ModelAxis::PosX, ModelAxis::NegX},
                                                  {ModelAxis::PosY, ModelAxis::NegY},
                                                  {ModelAxis::PosZ, ModelAxis::NegZ}};
            return {kAxes[axis][sign < 0 ? 1 : 0], true, "FBX UpAxis and UpAxisSign"};
        }
        return {ModelAxis::PosY, false, "FBX without UpAxis: +Y"};
    }
    if (has("3DS") || ext == "3ds")
        return {ModelAxis::PosY, false, "3DS is Z-up, turned to +Y by Assimp's reader"};
    if (ext == "stl")
        return {ModelAxis::PosZ, false, "STL says nothing: taken as Z-up, CAD's convention"};
    std::string upper = ext;
    std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    return {ModelAxis::PosY, false, (upper.empty() ? std::string("the file") : upper) + " says nothing: +Y"};
}

std::string assimpReason(Assimp::Importer &importer, const std::vector<std::string> &logged)
{
    std::string reason = importer.GetErrorString();
    if (reason.empty() && !logged.empty())
        reason = logged.front();
    if (reason.empty())
        reason = "the file could not be read";
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == '.' || reason.back() == ' '))
        reason.pop_back();
    return "Assimp: " + reason;
}

/// Assimp's part of importModel: read (the file, or `offText` when given: the canonical OFF of
/// the pre-check), check, post-process step by step, convert.
Result<ImportedModel> readModel(const std::string &path, const std::string &offText,
                                const ImportOptions &options)
{
    installLogger();
    Assimp::Importer importer;
    ProgressBridge progress(options.progress);
    HandlerGuard guard(importer, progress);
    ErrorCapture capture;
    const auto cancelled = [&] { return importError(path, "cancelled"); };

    // Points and lines are dropped by SortByPType; degenerate triangles removed outright.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
    // No absolute area test: markDegenerateTriangles judges each triangle at its mesh's scale.
    importer.SetPropertyBool(AI_CONFIG_PP_FD_CHECKAREA, false);
    const double crease = std::isfinite(options.creaseAngleDeg) ? options.creaseAngleDeg : kDefaultCreaseAngleDeg;
    importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, float(std::clamp(crease, 0.0, 175.0)));
    importer.SetPropertyBool(AI_CONFIG_PP_PTV_NORMALIZE, false);

    if (!progress.report(0.0f))
        return cancelled();
    progress.setWindow(0.0f, 0.4f);
    const aiScene *scene = nullptr;
    try {
        // Validation runs as the first post-processing step, after the checks below, so that
        // a file of points alone gets "no faces" rather than a validation message.
        scene = offText.empty() ? importer.ReadFile(path, 0)
                                : importer.ReadFileFromMemory(offText.data(), offText.size(), 0, "off");
    } catch (const std::exception &e) {
        return importError(path, std::string("Assimp: ") + e.what());
    }
    if (progress.cancelled())
        return cancelled();
    if (!scene)
        return importError(path, assimpReason(importer, capture.errors()));
    // A reader that logs an index out of range and goes on has clamped it (Assimp's OFF
    // reader does): the model would not be what the file says. Other logged errors (an FBX
    // layer that names missing normals, say) mean a part was skipped and stay non-fatal.
    for (const std::string &logged : capture.errors())
        if (logged.find("out of range") != std::string::npos)
            return importError(path, "Assimp: " + logged);
    if (auto bad = findNonFinite(*scene))
        return importError(path, *bad);
    const ModelUpAxis up = upAxisOf(*scene, path);
    const std::uint64_t trianglesRead = instancedTriangles(*scene);
    if (trianglesRead > options.maxTriangles)
        return importError(
            path, "model has " + std::to_string(trianglesRead) + " triangles, above the limit of " +
                      std::to_string(options.maxTriangles) + " (raise it with PHONG_MAX_MODEL_TRIANGLES=N)");
    if (trianglesRead == 0)
        return importError(path, "no faces (the file holds only points, lines or nothing)");

    // Assimp's own order of these steps (PostStepRegistry.cpp), one call each so that a
    // cancel is honoured between them. Smooth normals and joining share a spatial sort.
    const unsigned steps[] = {
        aiProcess_ValidateDataStructure,
        aiProcess_PreTransformVertices,
        aiProcess_Triangulate,
        aiProcess_FindDegenerates,
        aiProcess_SortByPType,
        aiProcess_FindInvalidData,
        aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices,
        aiProcess_ImproveCacheLocality,
    };
    const float stepCount = float(std::size(steps));
    for (size_t s = 0; s < std::size(steps); ++s) {
        progress.setWindow(0.4f + 0.55f * float(s) / stepCount, 0.4f + 0.55f * float(s + 1) / stepCount);
        if (steps[s] == aiProcess_FindDegenerates)  // the scene is the importer's, ours to edit
            markDegenerateTriangles(*const_cast<aiScene *>(scene));
        if (steps[s] & aiProcess_GenSmoothNormals)
            giveCornersTheirOwnVertices(*const_cast<aiScene *>(scene));
        try {
            scene = importer.ApplyPostProcessing(steps[s]);
        } catch (const std::exception &e) {
            return importError(path, std::string("Assimp: ") + e.what());
        }
        if (progress.cancelled() || !progress.report(0.4f + 0.55f * float(s + 1) / stepCount))
            return cancelled();
        if (!scene)
            return importError(path, assimpReason(importer, capture.errors()));
        if (sceneTriangles(*scene) > options.maxTriangles)
            return importError(path, "model has more than " + std::to_string(options.maxTriangles) +
                                         " triangles (raise it with PHONG_MAX_MODEL_TRIANGLES=N)");
    }

    ImportedModel model;
    model.up = up;
    Mesh &mesh = model.mesh;
    std::vector<char> materialUsed(scene->mNumMaterials, 0);
    bool hasUvs = true;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh *in = scene->mMeshes[m];
        if (!in || !(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !in->mVertices)
            continue;
        const std::uint64_t base = mesh.positions.size();
        if (base + in->mNumVertices > std::numeric_limits<std::uint32_t>::max())
            return importError(path, "model has more than 2^32 vertices");
        bool usedAny = false;
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace &face = in->mFaces[f];
            if (face.mNumIndices != 3)
                continue;  // SortByPType has removed points and lines; nothing else is left
            for (unsigned k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= in->mNumVertices)
                    return importError(path, "face " + std::to_string(f) + " of mesh " + std::to_string(m) +
                                                 " uses vertex " + std::to_string(face.mIndices[k]) + " of " +
                                                 std::to_string(in->mNumVertices));
                mesh.indices.push_back(static_cast<std::uint32_t>(base + face.mIndices[k]));
            }
            usedAny = true;
        }
        // CONTRACT §6: channel 0's (u, v); the model has uvs only when every mesh has them.
        hasUvs = hasUvs && in->mTextureCoords[0];
        for (unsigned v = 0; v < in->mNumVertices; ++v) {
            const aiVector3D &p = in->mVertices[v];
            mesh.positions.emplace_back(p.x, p.y, p.z);
            if (hasUvs)
                mesh.uvs.emplace_back(in->mTextureCoords[0][v].x, in->mTextureCoords[0][v].y);
            if (in->mNormals)
                mesh.normals.emplace_back(in->mNormals[v].x, in->mNormals[v].y, in->mNormals[v].z);
            else
                mesh.normals.emplace_back(0.0f, 0.0f, 0.0f);  // repaired below
        }
        if (usedAny && in->mMaterialIndex < scene->mNumMaterials)
            materialUsed[in->mMaterialIndex] = 1;
        if (!progress.report(0.95f + 0.05f * float(m + 1) / float(scene->mNumMeshes)))
            return cancelled();
    }
    if (mesh.indices.empty())
        return importError(path, "no faces (the file holds only points, lines or degenerate "
                                 "triangles)");
    if (!hasUvs || mesh.uvs.size() != mesh.positions.size())
        mesh.uvs.clear();
    for (const glm::vec3 &p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return importError(path, "a node transform makes a coordinate non-finite");
    repairNormals(mesh);

    model.boundsMin = glm::dvec3(std::numeric_limits<double>::infinity());
    model.boundsMax = -model.boundsMin;
    for (const glm::vec3 &p : mesh.positions) {
        model.boundsMin = glm::min(model.boundsMin, glm::dvec3(p));
        model.boundsMax = glm::max(model.boundsMax, glm::dvec3(p));
    }
    for (unsigned i = 0; i < scene->mNumMaterials; ++i)
        if (materialUsed[i] && scene->mMaterials[i] && !isPlaceholderMaterial(*scene->mMaterials[i])) {
            model.materials.push_back(convertMaterial(*scene->mMaterials[i]));
            // CONTRACT §6: the first diffuse or base-colour texture and the first specular one.
            const std::string folder = std::filesystem::path(path).parent_path().string();
            model.materials.back().kdMap.path =
                mapPath(*scene, *scene->mMaterials[i], {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR}, folder);
            model.materials.back().ksMap.path = mapPath(*scene, *scene->mMaterials[i], {aiTextureType_SPECULAR}, folder);
        }
    for (unsigned i = 0; i < scene->mNumTextures; ++i) {
        const aiTexture *t = scene->mTextures[i];
        // mHeight 0: mWidth bytes of an encoded file; else decoded texels, not kept.
        model.embeddedImages.emplace_back(t && t->mHeight == 0 && t->pcData
                                              ? std::string(reinterpret_cast<const char *>(t->pcData), t->mWidth)
                                              : std::string());
    }

    if (!progress.report(1.0f))
        return cancelled();
    return model;
}

}  // namespace

}  // namespace core

extern "C" {

__attribute__((visibility("default"))) int phongAssimpSupports(const char *extension)
{
    core::installLogger();
    Assimp::Importer importer;
    return importer.IsExtensionSupported(extension) ? 1 : 0;
}

__attribute__((visibility("default"))) void phongAssimpExtensions(std::string *out)
{
    core::installLogger();
    Assimp::Importer importer;
    importer.GetExtensionList(*out);
}

__attribute__((visibility("default"))) void phongAssimpVersion(std::string *out)
{
    *out = std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
           std::to_string(aiGetVersionPatch());
}

__attribute__((visibility("default"))) int phongAssimpImport(const std::string *path,
                                                             const std::string *offText,
                                                             const core::ImportOptions *options,
                                                             core::ImportedModel *out, core::Error *error)
{
    try {
        core::Result<core::ImportedModel> r = core::readModel(*path, *offText, *options);
        if (!r) {
            *error = r.error();
            return 0;
        }
        *out = std::move(r).value();
        return 1;
    } catch (const std::bad_alloc &) {
        *error = core::Error {*path, "", "out of memory while importing"};
    } catch (const std::exception &e) {
        *error = core::Error {*path, "", std::string("Assimp: ") + e.what()};
    }
    return 0;
}
}
