#pragma once
// Model files (OBJ, PLY, STL, OFF, glTF 2.0/GLB, Collada, FBX, 3DS and the rest of what
// Assimp 5.2 reads) turned into one triangle mesh plus the file's own materials.
// This header is the project's only window on Assimp: every Assimp call sits in
// modelimport.cpp. See docs/models.md for formats, post-processing, caps and test files.
#include "core/io/error.h"
#include "core/model/mesh.h"
#include "core/model/scene.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace core {

/// Built-in cap on the size of a model file: 512 MiB. Overridden by the environment variable
/// PHONG_MAX_MODEL_MIB (a positive whole number of MiB), read when ImportOptions is built.
inline constexpr std::uint64_t kDefaultMaxModelFileBytes = 512ull * 1024ull * 1024ull;
/// Built-in cap on the triangles of one model: 50 million (about 1.2 GiB of vertex data once
/// imported). Overridden by PHONG_MAX_MODEL_TRIANGLES (a positive whole number).
inline constexpr std::uint64_t kDefaultMaxModelTriangles = 50'000'000ull;

/// kDefaultMaxModelFileBytes, or PHONG_MAX_MODEL_MIB × 2^20 when that variable holds a positive
/// whole number.
std::uint64_t defaultMaxModelFileBytes();
/// kDefaultMaxModelTriangles, or PHONG_MAX_MODEL_TRIANGLES when it holds a positive whole number.
std::uint64_t defaultMaxModelTriangles();

struct ImportOptions
{
    // Not an aggregate: GCC 12 takes the std::function of a temporary ImportOptions made by
    // aggregate initialisation (`= {}` defaults) for uninitialised, and warnings are errors.
    ImportOptions() { }
    /// Files larger than this are refused before any parsing (default 512 MiB, see above).
    std::uint64_t maxFileBytes = defaultMaxModelFileBytes();
    /// Models with more triangles are refused, checked after reading and after each
    /// post-processing step (default 50 million, see above).
    std::uint64_t maxTriangles = defaultMaxModelTriangles();
    /// Called with the fraction done in [0, 1], never decreasing, last call 1 on success.
    /// Return false to cancel: importModel then returns the Error "cancelled". Assimp 5.2
    /// ignores its own handler's return value, so a cancel takes effect at the next stage
    /// boundary (after reading, between post-processing steps, during conversion).
    std::function<bool(float)> progress;
    /// Where a file gives no normals: a corner's normal is the mean of the face normals of the
    /// triangles around its position whose normal is within this angle of its own face's, so
    /// edges sharper than it stay hard (a cube is flat-faced, a sphere smooth). Degrees,
    /// clamped to [0, 175]; at 175 every face around a position is averaged (Assimp's "no
    /// limit"). Normals the file gives are kept whatever this is. The default is
    /// core::kDefaultCreaseAngleDeg (30°); a scene's File geometry says its own.
    double creaseAngleDeg = kDefaultCreaseAngleDeg;
};

/// An axis of a model's own coordinates, with its sign.
enum class ModelAxis { PosX, NegX, PosY, NegY, PosZ, NegZ };

/// Which axis of the imported mesh points up, and why that one.
struct ModelUpAxis
{
    ModelAxis axis = ModelAxis::PosY;
    /// True when the file says it (glTF by specification, Collada's up_axis, FBX's UpAxis);
    /// false for a format's convention (STL is taken as Z-up, 3DS's Z-up is turned by
    /// Assimp's reader) or the default +Y of formats that say nothing.
    bool fromFile = false;
    /// Where the axis came from, for the user: "glTF: +Y by specification", "FBX UpAxis".
    std::string source;
    bool operator==(const ModelUpAxis &) const = default;
};

/// "+X", "−Y" … as the user reads it (ASCII minus: "-Y").
std::string axisName(ModelAxis axis);

struct ImportedModel
{
    /// All triangle meshes of the file flattened into one, node transforms applied (so the
    /// mesh is in the file's world space); normals unit length, generated where absent.
    Mesh mesh;
    /// The file's own materials that some triangle mesh uses, in file order, converted to
    /// Phong (Ka, Kd, Ks × shininess strength, shininess). Placeholders that Assimp invents
    /// for formats without materials (unnamed, or named "DefaultMaterial") are left out.
    std::vector<Material> materials;
    /// CONTRACT §6: the images embedded in the file (a GLB's buffer views, a glTF's data URIs,
    /// …) by Assimp's texture index, as their encoded bytes (PNG or JPEG; "" for one Assimp
    /// holds decoded, which is not kept); a material's map "*N" names image N. importModelIsolated
    /// decodes them into mesh.embeddedTextures.
    std::vector<std::string> embeddedImages;
    /// Axis-aligned bounds of mesh.positions.
    glm::dvec3 boundsMin {0.0, 0.0, 0.0};
    glm::dvec3 boundsMax {0.0, 0.0, 0.0};
    /// The up axis of `mesh` (after Assimp's own conversions, which Collada and 3DS get).
    ModelUpAxis up;
};

/// Reads the model at `path` through Assimp with Triangulate, GenSmoothNormals (only where a
/// mesh has no normals, with options.creaseAngleDeg), JoinIdenticalVertices,
/// ValidateDataStructure, FindInvalidData, FindDegenerates (removing only the triangles that are
/// degenerate at their mesh's own scale: twice the area at most (2⁻²⁴·D)², D the diagonal of
/// the mesh's box; Assimp's absolute area test is off), SortByPType (points and lines dropped),
/// ImproveCacheLocality and PreTransformVertices.
/// Before Assimp runs: the path must hold no NUL or control character (core::pathProblem; the
/// format is judged from the same string the OS opens), the file must exist, be a regular file, be non-empty, be no larger than
/// options.maxFileBytes and have an extension Assimp reads; then, per format, the checks that
/// keep Assimp 5.2.5 from allocating what a header claims, hanging or overflowing its stack
/// (PLY header and lists, OFF read strictly and passed on as canonical text, binary STL count,
/// GLB container and glTF JSON, Collada index lists, nesting depth of XML, ASCII FBX and glTF
/// nodes; docs/models.md lists them). After reading: no index out of range logged by the
/// reader, finite coordinates, at least one triangle and at most options.maxTriangles
/// (counted per node instance), then validation; after each step the cap again; indices in
/// range at the end.
/// Errors: Error{path, where, reason}, where = "line N" when a check of ours knows the line;
/// reasons that come from Assimp start with "Assimp: ".
Result<ImportedModel> importModel(const std::string &path, const ImportOptions &options = {});

/// The checks importModel makes on a file's bytes before Assimp reads them (the PLY, STL, OFF,
/// glTF/GLB, Collada and ASCII FBX checks above), for the format of `extension` (".ply", any
/// case), on `bytes` held in memory: the problem as an Error{label, where, reason}, or nullopt
/// (also for formats without checks). Used by importModel and by the fuzz target.
std::optional<Error> precheckModelBytes(const std::string &label, const std::string &extension,
                                        const std::string &bytes);

/// True when Assimp has a reader for the extension of `path` (case-insensitive).
bool isModelFileSupported(const std::string &path);
/// Every extension Assimp reads, as "*.3ds;*.obj;..." (for file dialogs).
std::string supportedModelExtensions();
/// The Assimp library's version as "major.minor.patch" (Help → About).
std::string assimpVersion();

}  // namespace core
