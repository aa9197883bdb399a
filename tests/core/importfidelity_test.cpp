// Imported models as their authors made them (docs/models.md): no triangle is lost to an
// absolute size test, a model scaled by 10⁻³ or 10³ imports exactly as the unscaled one up to
// scale, normals made for files without them keep a cube's edges hard and a sphere smooth,
// the up axis comes from the file where it says it, and what Assimp accepts is accepted.
#include "core/io/isolatedimport.h"
#include "core/io/modelimport.h"
#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"
#include "support/testfiles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace {

using ImportedModel = core::ImportedModel;
using ModelAxis = core::ModelAxis;
const std::string kModels = PHONG_TEST_DATA_DIR "/models/";

/// Writes `text` as `name` in the running test's own folder; its path.
std::string writeIn(const testfiles::TempDir &dir, const std::string &name, const std::string &text)
{
    testfiles::writeBytes(dir.file(name), text);
    return dir.file(name);
}

ImportedModel load(const std::string &path, const core::ImportOptions &options = {})
{
    auto r = core::importModel(path, options);
    EXPECT_TRUE(r.ok()) << path << ": " << (r.ok() ? "" : r.error().message());
    return r.ok() ? std::move(r).value() : ImportedModel {};
}

/// A UV sphere of `radius` as OBJ text without normals: `segments` longitudes, segments/2
/// latitudes, a fan of triangles at each pole and two triangles per quad between.
std::string sphereObj(double radius, int segments)
{
    const int rings = segments / 2;
    std::ostringstream o;
    o.precision(9);
    o << "v 0 " << radius << " 0\n";
    for (int j = 1; j < rings; ++j) {
        const double theta = M_PI * j / rings;
        for (int i = 0; i < segments; ++i) {
            const double phi = 2.0 * M_PI * i / segments;
            o << "v " << radius * std::sin(theta) * std::sin(phi) << " " << radius * std::cos(theta) << " "
              << radius * std::sin(theta) * std::cos(phi) << "\n";
        }
    }
    o << "v 0 " << -radius << " 0\n";
    const auto ringVertex = [&](int j, int i) { return 2 + (j - 1) * segments + (i % segments); };
    const int south = 2 + (rings - 1) * segments;
    for (int i = 0; i < segments; ++i)
        o << "f 1 " << ringVertex(1, i) << " " << ringVertex(1, i + 1) << "\n";
    for (int j = 1; j + 1 < rings; ++j)
        for (int i = 0; i < segments; ++i) {
            const int a = ringVertex(j, i), b = ringVertex(j + 1, i), c = ringVertex(j + 1, i + 1),
                      d = ringVertex(j, i + 1);
            o << "f " << a << " " << b << " " << c << "\n" << "f " << a << " " << c << " " << d << "\n";
        }
    for (int i = 0; i < segments; ++i)
        o << "f " << south << " " << ringVertex(rings - 1, i + 1) << " " << ringVertex(rings - 1, i) << "\n";
    return o.str();
}

constexpr int kSphereSegments = 128;
constexpr size_t kSphereTriangles = 2 * kSphereSegments * (kSphereSegments / 2 - 1);

/// `scaled` is `base` times `factor`: the same triangles and vertices in the same order,
/// positions in proportion, the same normals.
void expectSameUpToScale(const ImportedModel &base, const ImportedModel &scaled, double factor)
{
    ASSERT_EQ(scaled.mesh.indices, base.mesh.indices);
    ASSERT_EQ(scaled.mesh.positions.size(), base.mesh.positions.size());
    for (size_t v = 0; v < base.mesh.positions.size(); ++v) {
        const glm::dvec3 expected = glm::dvec3(base.mesh.positions[v]) * factor;
        ASSERT_LE(glm::length(glm::dvec3(scaled.mesh.positions[v]) - expected),
                  1e-6 * glm::length(base.boundsMax - base.boundsMin) * factor)
            << "vertex " << v;
        ASSERT_NEAR(glm::dot(scaled.mesh.normals[v], base.mesh.normals[v]), 1.0f, 1e-5f) << "vertex " << v;
    }
}

/// Every corner's normal is its triangle's own normal (flat faces).
void expectFlatFaces(const core::Mesh &m)
{
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(glm::dot(m.normals[m.indices[t + k]], n), 1.0f, 1e-5f) << "triangle " << t / 3;
    }
}

}  // namespace

// ---- 1. keep what the file holds --------------------------------------------------------------

TEST(ImportFidelity, aFineSphereATenthOfAUnitAcrossKeepsEveryTriangle)
{
    const testfiles::TempDir dir("phong-importfidelity-");
    // Its pole triangles have areas near 10⁻⁷: Assimp's absolute test (below 10⁻⁶) removed them.
    const ImportedModel m = load(writeIn(dir, "fine-sphere.obj", sphereObj(0.05, kSphereSegments)));
    EXPECT_EQ(m.mesh.triangleCount(), kSphereTriangles);
    EXPECT_NEAR(m.boundsMax.y - m.boundsMin.y, 0.1, 1e-7);
}

TEST(ImportFidelity, aSphereScaledByAThousandthOrAThousandImportsExactlyAsTheUnscaledOne)
{
    const testfiles::TempDir dir("phong-importfidelity-");
    const ImportedModel base = load(writeIn(dir, "sphere-1.obj", sphereObj(1.0, kSphereSegments)));
    ASSERT_EQ(base.mesh.triangleCount(), kSphereTriangles);
    for (double factor : {1e-3, 1e3}) {
        SCOPED_TRACE(factor);
        const ImportedModel scaled =
            load(writeIn(dir, "sphere-scaled.obj", sphereObj(factor, kSphereSegments)));
        expectSameUpToScale(base, scaled, factor);
    }
}

TEST(ImportFidelity, aMillimetreCubeLoadsAsTheMetreCubeAndTheKilometreCube)
{
    const ImportedModel metre = load(kModels + "cube-1m.obj");
    ASSERT_EQ(metre.mesh.triangleCount(), 12u);
    expectSameUpToScale(metre, load(kModels + "cube-1mm.obj"), 1e-3);
    expectSameUpToScale(metre, load(kModels + "cube-1km.obj"), 1e3);
}

TEST(ImportFidelity, onlyTrianglesDegenerateAtTheirMeshsOwnScaleAreRemoved)
{
    const testfiles::TempDir dir("phong-importfidelity-");
    // A unit square of two triangles plus a triangle with all corners on one line and one
    // with two corners at the same place: the two degenerate ones go, the square stays.
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0\n"
                            "f 1 2 3\nf 1 3 4\nf 1 5 3\nf 2 2 4\n";
    const ImportedModel m = load(writeIn(dir, "degenerate.obj", obj));
    EXPECT_EQ(m.mesh.triangleCount(), 2u);
    // A triangle of 10⁻¹⁰ square units in a mesh of that size is a triangle, not a point.
    const ImportedModel tiny = load(writeIn(dir, "tiny.obj", "v 0 0 0\nv 1e-5 0 0\nv 0 2e-5 0\nf 1 2 3\n"));
    EXPECT_EQ(tiny.mesh.triangleCount(), 1u);
}

// ---- 3. normals like the author's tools ---------------------------------------------------------

TEST(ImportFidelity, aCubeWithoutNormalsHasFlatFacesWhetherOrNotItsCornersAreShared)
{
    for (const char *name : {"cube-1m.obj", "cube-shared.ply", "cube-1mm.obj"}) {
        SCOPED_TRACE(name);
        const ImportedModel m = load(kModels + name);
        ASSERT_EQ(m.mesh.triangleCount(), 12u);
        EXPECT_EQ(m.mesh.positions.size(), 24u) << "four corners per face";
        expectFlatFaces(m.mesh);
    }
}

TEST(ImportFidelity, aSphereWithoutNormalsStaysSmooth)
{
    const testfiles::TempDir dir("phong-importfidelity-");
    const ImportedModel m = load(writeIn(dir, "smooth-sphere.obj", sphereObj(1.0, kSphereSegments)));
    // One vertex per position: no edge of the sphere is a crease.
    EXPECT_EQ(m.mesh.positions.size(), size_t(kSphereSegments * (kSphereSegments / 2 - 1) + 2));
    for (size_t v = 0; v < m.mesh.positions.size(); ++v)
        ASSERT_GT(glm::dot(m.mesh.normals[v], glm::normalize(m.mesh.positions[v])), 0.999f) << "vertex " << v;
}

TEST(ImportFidelity, theCreaseAngleIsAnImportOption)
{
    core::ImportOptions options;
    options.creaseAngleDeg = 100.0;  // above the cube's 90° edges: every corner is smoothed
    const ImportedModel m = load(kModels + "cube-shared.ply", options);
    ASSERT_EQ(m.mesh.positions.size(), 8u);
    // Assimp averages the unit normals of the triangles at a corner (how many of each face's
    // depends on where the quads were split): the diagonal, or (2, 1, 1)/√6 in the corner's
    // octant, 19.5° from it. Not one face's normal, as at 30°.
    for (size_t v = 0; v < 8; ++v)
        EXPECT_GE(glm::dot(m.mesh.normals[v], glm::normalize(m.mesh.positions[v])), std::sqrt(8.0f / 9.0f) - 1e-5f);
}

TEST(ImportFidelity, aScenesFileGeometryCarriesItsCreaseAngleToTheImport)
{
    core::Scene s = core::defaultScene();
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = "cube-shared.ply";
    const std::string plain = core::writeScene(s);
    EXPECT_EQ(plain.find("creaseAngleDeg"), std::string::npos) << "the default is not written";
    s.objects[0].geometry.creaseAngleDeg = 100.0;
    const std::string text = core::writeScene(s);
    auto read = core::parseScene(text, "scene.json");
    ASSERT_TRUE(read.ok()) << read.error().message();
    EXPECT_EQ(read.value().objects[0].geometry.creaseAngleDeg, 100.0);
    auto meshes = core::loadSceneMeshes(read.value(), kModels, core::SceneMeshOptions());
    ASSERT_TRUE(meshes.ok()) << meshes.error().message();
    EXPECT_EQ(meshes.value()[0]->positions.size(), 8u) << "100° smooths the cube's 90° edges";
    auto plainRead = core::parseScene(plain, "scene.json");
    ASSERT_TRUE(plainRead.ok());
    meshes = core::loadSceneMeshes(plainRead.value(), kModels, core::SceneMeshOptions());
    ASSERT_TRUE(meshes.ok()) << meshes.error().message();
    EXPECT_EQ(meshes.value()[0]->positions.size(), 24u) << "30° keeps them hard";

    for (const char *bad : {"-1", "181", "\"wide\""}) {
        std::string wrong = text;
        const size_t at = wrong.find("100", wrong.find("creaseAngleDeg"));
        wrong.replace(at, wrong.find_first_not_of("0123456789.", at) - at, bad);
        auto r = core::parseScene(wrong, "scene.json");
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_EQ(r.error().where, "objects[0].geometry.creaseAngleDeg") << r.error().message();
    }
}

TEST(ImportFidelity, normalsTheFileGivesAreKept)
{
    const testfiles::TempDir dir("phong-importfidelity-");
    // A cube whose author gave each corner the diagonal normal (a smooth cube, on purpose).
    std::string obj;
    for (int c = 0; c < 8; ++c) {
        const int x = (c & 4) ? 1 : -1, y = (c & 2) ? 1 : -1, z = (c & 1) ? 1 : -1;
        obj += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
        obj += "vn " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
    }
    for (const char *quad : {"1 2 4 3", "5 7 8 6", "1 5 6 2", "3 4 8 7", "1 3 7 5", "2 6 8 4"}) {
        std::istringstream in(quad);
        obj += "f";
        for (int k = 0; k < 4; ++k) {
            int i = 0;
            in >> i;
            obj += " " + std::to_string(i) + "//" + std::to_string(i);
        }
        obj += "\n";
    }
    const ImportedModel m = load(writeIn(dir, "smooth-cube.obj", obj));
    ASSERT_EQ(m.mesh.positions.size(), 8u);
    for (size_t v = 0; v < 8; ++v)
        EXPECT_NEAR(glm::dot(m.mesh.normals[v], glm::normalize(m.mesh.positions[v])), 1.0f, 1e-6f);
}

// ---- 2. the up axis ---------------------------------------------------------------------------

TEST(ImportFidelity, theUpAxisComesFromTheFileWhereItSaysIt)
{
    struct Case
    {
        const char *file;
        ModelAxis axis;
        bool fromFile;
    };
    const Case cases[] = {
        {"tetra.gltf", ModelAxis::PosY, true},      // glTF: +Y by specification
        {"tetra.dae", ModelAxis::PosY, true},       // <up_axis>Y_UP</up_axis>
        {"tetra-zup.dae", ModelAxis::PosY, true},   // Z_UP, which Assimp's reader turns to +Y
        {"tetra.fbx", ModelAxis::PosY, true},       // UpAxis 1
        {"tetra-zup.fbx", ModelAxis::PosZ, true},   // UpAxis 2, left as it is by Assimp
        {"tetra.3ds", ModelAxis::PosY, false},      // Z-up, turned to +Y by Assimp's reader
        {"tetra-ascii.stl", ModelAxis::PosZ, false},  // says nothing: CAD's Z-up
        {"tetra.obj", ModelAxis::PosY, false},      // says nothing: +Y
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.file);
        const ImportedModel m = load(kModels + c.file);
        EXPECT_EQ(m.up.axis, c.axis) << core::axisName(m.up.axis) << " (" << m.up.source << ")";
        EXPECT_EQ(m.up.fromFile, c.fromFile) << m.up.source;
        EXPECT_FALSE(m.up.source.empty());
    }
    // Collada's Z_UP really was applied: the file's corner (1, 1, 1) is now at (1, 1, −1).
    const ImportedModel zUp = load(kModels + "tetra-zup.dae");
    bool found = false;
    for (const glm::vec3 &p : zUp.mesh.positions)
        found = found || glm::length(p - glm::vec3(1, 1, -1)) < 1e-6f;
    EXPECT_TRUE(found);
}

TEST(ImportFidelity, theUpAxisCrossesTheIsolatedImport)
{
    const core::IsolatedImportOptions options;
    auto r = core::importModelIsolated(kModels + "tetra-zup.fbx", options);
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value().up, load(kModels + "tetra-zup.fbx").up);
}

TEST(ImportFidelity, glmarksHorseStandsOnItsFeetAlongTheAxisReported)
{
    const std::string horse = "/usr/share/glmark2/models/horse.3ds";
    if (!std::filesystem::exists(horse))
        GTEST_SKIP() << horse << " is not installed (Debian glmark2-data)";
    const ImportedModel m = load(horse);
    ASSERT_EQ(m.up.axis, ModelAxis::PosY) << m.up.source;
    // A horse's body is above its legs: its surface's centre of area lies above the middle of
    // its height (the upside-down horse of the old rule had it below).
    double area = 0.0, centroidY = 0.0;
    for (size_t t = 0; t < m.mesh.indices.size(); t += 3) {
        const glm::dvec3 a(m.mesh.positions[m.mesh.indices[t]]), b(m.mesh.positions[m.mesh.indices[t + 1]]),
            c(m.mesh.positions[m.mesh.indices[t + 2]]);
        const double s = 0.5 * glm::length(glm::cross(b - a, c - a));
        area += s;
        centroidY += s * (a.y + b.y + c.y) / 3.0;
    }
    centroidY /= area;
    std::printf("[ info     ] horse: centre of area at y = %g, box %g .. %g\n", centroidY, m.boundsMin.y,
                m.boundsMax.y);
    EXPECT_GT(centroidY, 0.5 * (m.boundsMin.y + m.boundsMax.y));
}

// ---- 4. accept what Assimp accepts; nothing on stderr ------------------------------------------

TEST(ImportFidelity, aGltf1FileWithTheNumberOneAsItsVersionLoads)
{
    const ImportedModel m = load(kModels + "tetra-gltf1-numeric-version.gltf");
    EXPECT_EQ(m.mesh.triangleCount(), 4u);
    EXPECT_EQ(m.up.axis, ModelAxis::PosY);
}

TEST(ImportFidelity, theOpenDdlParsersLineNeverReachesStderr)
{
    const testfiles::TempDir dir("phong-importfidelity-");
    // This process's stderr goes to a file for the call; the import's child inherits it.
    const std::string capture = dir.file("stderr.txt");
    std::fflush(stderr);
    const int saved = ::dup(STDERR_FILENO);
    const int fd = ::open(capture.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
    const core::IsolatedImportOptions options;
    auto r = core::importModelIsolated(kModels + "no-node.ogex", options);
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
    EXPECT_FALSE(r.ok());
    std::ifstream in(capture);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "");
}
