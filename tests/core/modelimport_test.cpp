// Model import through the Assimp adapter: every listed format loads the same tetrahedron,
// real models load, and every kind of bad file gives a one-line Error quickly.
#include "core/io/modelimport.h"
#include "core/view/meshculling.h"
#include "support/testfiles.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using core::ImportedModel;
using core::importModel;
using core::ImportOptions;

namespace {

const std::string kModels = std::string(PHONG_TEST_DATA_DIR) + "/models/";
const std::string kGlmark = "/usr/share/glmark2/models/";

// The regular tetrahedron of tests/data/models: vertices at alternate corners of [-1, 1]^3,
// faces counter-clockwise seen from outside.
const float kV[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
const std::uint32_t kF[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};

fs::path scratchDir()
{
    static const fs::path dir = testfiles::makeScratchDir("phong-modelimport-");
    return dir;
}

/// Removes the scratch folder when the whole run ends.
[[maybe_unused]] ::testing::Environment *const kScratchCleanup =
    ::testing::AddGlobalTestEnvironment(new testfiles::RemoveAtEnd(scratchDir));

std::string writeFile(const std::string &name, const std::string &bytes)
{
    const fs::path p = scratchDir() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p.string();
}

std::string readFile(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

template<typename T>
void put(std::string &s, T v)
{
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
}

std::string binaryStl(std::uint32_t claimedCount, size_t writtenTriangles)
{
    std::string s(80, ' ');
    s.replace(0, 20, "binary tetrahedron  ");
    put<std::uint32_t>(s, claimedCount);
    for (size_t t = 0; t < writtenTriangles; ++t) {
        const auto &f = kF[t % 4];
        const glm::vec3 a(kV[f[0]][0], kV[f[0]][1], kV[f[0]][2]);
        const glm::vec3 b(kV[f[1]][0], kV[f[1]][1], kV[f[1]][2]);
        const glm::vec3 c(kV[f[2]][0], kV[f[2]][1], kV[f[2]][2]);
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (const glm::vec3 &v : {n, a, b, c})
            for (int i = 0; i < 3; ++i)
                put<float>(s, v[i]);
        put<std::uint16_t>(s, 0);
    }
    return s;
}

std::string binaryPly(std::uint32_t claimedVertices)
{
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(claimedVertices) +
                    "\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto &v : kV)
        for (float c : v)
            put<float>(s, c);
    for (const auto &f : kF) {
        put<std::uint8_t>(s, 3);
        for (std::uint32_t i : f)
            put<std::int32_t>(s, static_cast<std::int32_t>(i));
    }
    return s;
}

/// GLB 2.0: 12-byte header, a JSON chunk and a BIN chunk (each padded to 4 bytes).
std::string glb()
{
    std::string bin;
    for (const auto &v : kV)
        for (float c : v)
            put<float>(bin, c);
    for (const auto &f : kF)
        for (std::uint32_t i : f)
            put<std::uint16_t>(bin, static_cast<std::uint16_t>(i));
    std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
                       R"("nodes":[{"mesh":0,"translation":[0,5,0]}],)"
                       R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
                       R"("buffers":[{"byteLength":72}],)"
                       R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},)"
                       R"({"buffer":0,"byteOffset":48,"byteLength":24}],)"
                       R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3",)"
                       R"("min":[-1,-1,-1],"max":[1,1,1]},)"
                       R"({"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}]})";
    while (json.size() % 4)
        json += ' ';
    while (bin.size() % 4)
        bin += '\0';
    std::string s = "glTF";
    put<std::uint32_t>(s, 2);
    put<std::uint32_t>(s, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    put<std::uint32_t>(s, static_cast<std::uint32_t>(json.size()));
    put<std::uint32_t>(s, 0x4E4F534A);  // "JSON"
    s += json;
    put<std::uint32_t>(s, static_cast<std::uint32_t>(bin.size()));
    put<std::uint32_t>(s, 0x004E4942);  // "BIN\0"
    s += bin;
    return s;
}

void expectUnitNormals(const core::Mesh &m)
{
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (const glm::vec3 &n : m.normals)
        ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

void expectIndicesInRange(const core::Mesh &m)
{
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (std::uint32_t i : m.indices)
        ASSERT_LT(i, m.positions.size());
}

/// Every triangle faces away from `centre` (counter-clockwise seen from outside) and every
/// vertex normal points outwards: true of any convex solid around `centre`.
void expectOutwardFacing(const core::Mesh &m, glm::vec3 centre)
{
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 faceNormal = glm::cross(b - a, c - a);
        EXPECT_GT(glm::dot(faceNormal, (a + b + c) / 3.0f - centre), 0.0f) << "triangle " << t / 3;
    }
    for (size_t v = 0; v < m.positions.size(); ++v)
        EXPECT_GT(glm::dot(m.normals[v], m.positions[v] - centre), 0.0f) << "vertex " << v;
}

/// The tetrahedron, translated by `offset`, loaded from any format.
void expectTetrahedron(const std::string &path, glm::dvec3 offset = {0, 0, 0})
{
    SCOPED_TRACE(path);
    auto r = importModel(path);
    ASSERT_TRUE(r.ok()) << r.error().message();
    const ImportedModel &m = r.value();
    EXPECT_EQ(m.mesh.triangleCount(), 4u);
    expectIndicesInRange(m.mesh);
    expectUnitNormals(m.mesh);
    expectOutwardFacing(m.mesh, glm::vec3(offset));
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(m.boundsMin[i], offset[i] - 1.0, 1e-6);
        EXPECT_NEAR(m.boundsMax[i], offset[i] + 1.0, 1e-6);
    }
}

std::string reasonOf(const std::string &path, const ImportOptions &options = {})
{
    auto r = importModel(path, options);
    EXPECT_FALSE(r.ok()) << path << " loaded but should not";
    if (r.ok())
        return "";
    EXPECT_EQ(r.error().file, path);
    EXPECT_EQ(r.error().message().find('\n'), std::string::npos) << "one line";
    return r.error().reason;
}

/// Imports and prints the time taken (not asserted: tests never assert wall-clock times).
std::string timedReason(const std::string &label, const std::string &path)
{
    const auto t0 = std::chrono::steady_clock::now();
    std::string reason = reasonOf(path);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ timing   ] %s rejected in %.3f ms: %s\n", label.c_str(), ms, reason.c_str());
    return reason;
}

bool contains(const std::string &s, const std::string &part)
{
    return s.find(part) != std::string::npos;
}

}  // namespace

// ---- every listed format loads ---------------------------------------------------------------

TEST(ModelImport, objWithoutNormalsGetsFlatNormalsAtEdgesSharperThanTheCreaseAngle)
{
    auto r = importModel(kModels + "tetra.obj");
    ASSERT_TRUE(r.ok()) << r.error().message();
    const core::Mesh &m = r.value().mesh;
    // The faces of a regular tetrahedron meet at 109.5°, beyond the 30° crease angle: every
    // corner keeps its face's normal, so JoinIdenticalVertices leaves three vertices a corner
    // (tests/core/importfidelity_test.cpp checks each normal against its face's).
    EXPECT_EQ(m.positions.size(), 12u);
    expectTetrahedron(kModels + "tetra.obj");
}

TEST(ModelImport, plyAsciiLoads)
{
    expectTetrahedron(kModels + "tetra-ascii.ply");
}

TEST(ModelImport, plyBinaryLoads)
{
    expectTetrahedron(writeFile("tetra-binary.ply", binaryPly(4)));
}

TEST(ModelImport, stlAsciiLoadsWithItsFaceNormals)
{
    auto r = importModel(kModels + "tetra-ascii.stl");
    ASSERT_TRUE(r.ok()) << r.error().message();
    const core::Mesh &m = r.value().mesh;
    // STL stores one normal per facet, so corners are not shared: every vertex normal equals
    // the normal of its triangle.
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(glm::dot(m.normals[m.indices[t + k]], n), 1.0f, 1e-5f);
    }
    expectTetrahedron(kModels + "tetra-ascii.stl");
}

TEST(ModelImport, stlBinaryLoads)
{
    expectTetrahedron(writeFile("tetra-binary.stl", binaryStl(4, 4)));
}

TEST(ModelImport, offLoads)
{
    expectTetrahedron(kModels + "tetra.off");
}

TEST(ModelImport, gltfWithEmbeddedBufferLoadsWithItsNodeTranslation)
{
    expectTetrahedron(kModels + "tetra.gltf", {10, 0, 0});
}

TEST(ModelImport, glbLoadsWithItsNodeTranslation)
{
    expectTetrahedron(writeFile("tetra.glb", glb()), {0, 5, 0});
}

TEST(ModelImport, colladaLoads)
{
    expectTetrahedron(kModels + "tetra.dae");
}

TEST(ModelImport, fbxAsciiLoads)
{
    expectTetrahedron(kModels + "tetra.fbx");
}

TEST(ModelImport, threeDsLoads)
{
    expectTetrahedron(kModels + "tetra.3ds");
}

TEST(ModelImport, objMaterialIsConvertedExactly)
{
    auto r = importModel(kModels + "tetra-material.obj");
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r.value().materials.size(), 1u) << "Assimp's placeholder material is left out";
    const core::Material &brass = r.value().materials[0];
    EXPECT_EQ(brass.name, "brass");
    EXPECT_EQ(brass.ka, core::Color(0.25, 0.125, 0.0625));
    EXPECT_EQ(brass.kd, core::Color(0.5, 0.375, 0.25));
    EXPECT_EQ(brass.ks, core::Color(0.75, 0.75, 0.5));
    EXPECT_EQ(brass.shininess, 64.0);
}

TEST(ModelImport, gltfBaseColourBecomesDiffuse)
{
    auto r = importModel(kModels + "tetra.gltf");
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r.value().materials.size(), 1u);
    EXPECT_EQ(r.value().materials[0].name, "red");
    EXPECT_NEAR(r.value().materials[0].kd.r, 0.8, 1e-6);
    EXPECT_NEAR(r.value().materials[0].kd.g, 0.1, 1e-6);
}

TEST(ModelImport, fileWithoutMaterialsYieldsNoMaterials)
{
    auto r = importModel(kModels + "tetra.obj");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_TRUE(r.value().materials.empty());
}

TEST(ModelImport, progressIsMonotoneAndEndsAtOne)
{
    std::vector<float> seen;
    ImportOptions o;
    o.progress = [&](float f) {
        seen.push_back(f);
        return true;
    };
    ASSERT_TRUE(importModel(kModels + "tetra.obj", o).ok());
    ASSERT_GE(seen.size(), 3u);
    for (size_t i = 1; i < seen.size(); ++i)
        EXPECT_GE(seen[i], seen[i - 1]);
    EXPECT_GE(seen.front(), 0.0f);
    EXPECT_EQ(seen.back(), 1.0f);
}

// ---- real models no one here wrote (Debian glmark2-data) -------------------------------------

void expectRealModel(const std::string &name, size_t minTriangles)
{
    SCOPED_TRACE(name);
    auto r = importModel(kGlmark + name);
    ASSERT_TRUE(r.ok()) << r.error().message();
    const ImportedModel &m = r.value();
    std::printf("[ info     ] %s: %zu triangles, %zu vertices, bounds (%g %g %g)..(%g %g %g)\n", name.c_str(),
                m.mesh.triangleCount(), m.mesh.positions.size(), m.boundsMin.x, m.boundsMin.y, m.boundsMin.z,
                m.boundsMax.x, m.boundsMax.y, m.boundsMax.z);
    const core::NormalSide side = core::normalSide(m.mesh);
    std::printf("[ info     ] %s: vertex normals on the %s side of all triangles but %zu\n", name.c_str(),
                side.side > 0 ? "counter-clockwise" : side.side < 0 ? "clockwise" : "same (no side)", side.others.size());
    EXPECT_GE(m.mesh.triangleCount(), minTriangles);
    expectIndicesInRange(m.mesh);
    expectUnitNormals(m.mesh);
    for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(std::isfinite(m.boundsMin[i]) && std::isfinite(m.boundsMax[i]));
        EXPECT_LT(m.boundsMin[i], m.boundsMax[i]) << "a solid model has extent on every axis";
    }
    for (const glm::vec3 &p : m.mesh.positions)
        for (int i = 0; i < 3; ++i) {
            ASSERT_GE(p[i], m.boundsMin[i]);
            ASSERT_LE(p[i], m.boundsMax[i]);
        }
}

TEST(ModelImport, glmarkBunnyObjLoads)
{
    expectRealModel("bunny.obj", 60000);
}
TEST(ModelImport, glmarkHorse3dsLoads)
{
    expectRealModel("horse.3ds", 7000);
}
TEST(ModelImport, glmarkCat3dsLoads)
{
    expectRealModel("cat.3ds", 14000);
}

// ---- bad models ------------------------------------------------------------------------------

TEST(ModelImportErrors, missingFile)
{
    EXPECT_EQ(reasonOf(kModels + "no-such-model.obj"), "no such file");
}

TEST(ModelImportErrors, directory)
{
    EXPECT_TRUE(contains(reasonOf(scratchDir().string()), "directory"));
}

TEST(ModelImportErrors, unsupportedExtension)
{
    const std::string reason = reasonOf(writeFile("tetra.xyz", readFile(kModels + "tetra.obj")));
    EXPECT_TRUE(contains(reason, "unsupported model format '.xyz'")) << reason;
}

TEST(ModelImportErrors, noExtension)
{
    EXPECT_TRUE(contains(reasonOf(writeFile("tetra", readFile(kModels + "tetra.obj"))), "no file extension"));
}

TEST(ModelImportErrors, emptyFile)
{
    EXPECT_EQ(reasonOf(writeFile("empty.obj", "")), "file is empty");
}

TEST(ModelImportErrors, truncatedBinaryStl)
{
    const std::string whole = binaryStl(4, 4);
    const std::string reason = reasonOf(writeFile("truncated.stl", whole.substr(0, whole.size() / 2)));
    EXPECT_TRUE(contains(reason, "claims 4 triangles")) << reason;
}

TEST(ModelImportErrors, truncatedBinaryPly)
{
    const std::string whole = binaryPly(4);
    const std::string reason = reasonOf(writeFile("truncated.ply", whole.substr(0, whole.size() - 30)));
    EXPECT_FALSE(reason.empty());
}

TEST(ModelImportErrors, truncatedGlb)
{
    const std::string whole = glb();
    EXPECT_TRUE(
        contains(reasonOf(writeFile("truncated.glb", whole.substr(0, whole.size() / 2))), "GLB header says"));
}

TEST(ModelImportErrors, garbageBytes)
{
    std::mt19937 rng(7);
    std::string junk(4096, '\0');
    for (char &c : junk)
        c = static_cast<char>(rng() & 0xFF);
    for (const char *ext : {".glb", ".3ds", ".ply", ".fbx", ".dae", ".stl", ".off", ".obj"}) {
        SCOPED_TRACE(ext);
        const std::string reason = reasonOf(writeFile(std::string("garbage") + ext, junk));
        EXPECT_FALSE(reason.empty());
    }
}

TEST(ModelImportErrors, objFaceIndexOutOfRange)
{
    const std::string path = writeFile("out-of-range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 99\n");
    EXPECT_TRUE(contains(reasonOf(path), "Assimp: ")) << reasonOf(path);
}

TEST(ModelImportErrors, offFaceIndexOutOfRange)
{
    // Assimp's OFF reader clamps such an index and logs an error; the import must fail.
    const std::string path = writeFile("out-of-range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n");
    EXPECT_TRUE(contains(reasonOf(path), "out of range")) << reasonOf(path);
}

TEST(ModelImportErrors, objWithOnlyVerticesHasNoFaces)
{
    const std::string path = writeFile("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_TRUE(contains(reasonOf(path), "no faces")) << reasonOf(path);
}

TEST(ModelImportErrors, objWithOnlyLinesHasNoFaces)
{
    const std::string path = writeFile("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
    EXPECT_TRUE(contains(reasonOf(path), "no faces")) << reasonOf(path);
}

TEST(ModelImportErrors, nanCoordinates)
{
    const std::string obj = writeFile("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_TRUE(contains(reasonOf(obj), "non-finite")) << reasonOf(obj);
    const std::string ply =
        writeFile("inf.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n");
    EXPECT_TRUE(contains(reasonOf(ply), "non-finite")) << reasonOf(ply);
}

TEST(ModelImportErrors, fileAboveTheSizeCapIsRefusedBeforeParsing)
{
    ImportOptions o;
    o.maxFileBytes = 100;
    const std::string reason = reasonOf(kModels + "tetra.gltf", o);
    EXPECT_TRUE(contains(reason, "above the limit of 100 bytes")) << reason;
    EXPECT_TRUE(contains(reason, "PHONG_MAX_MODEL_MIB")) << reason;
}

TEST(ModelImportErrors, modelAboveTheTriangleCapIsRefused)
{
    ImportOptions o;
    o.maxTriangles = 3;
    const std::string reason = reasonOf(kModels + "tetra.obj", o);
    EXPECT_TRUE(contains(reason, "4 triangles, above the limit of 3")) << reason;
}

TEST(ModelImportErrors, plyAsciiBillionVertexHeaderFailsFast)
{
    const std::string path =
        writeFile("billion-ascii.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                  "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const std::string reason = timedReason("ASCII PLY, 10^9 vertices", path);
    EXPECT_TRUE(contains(reason, "claims 1000000000 'vertex' elements")) << reason;
}

TEST(ModelImportErrors, plyBinaryBillionVertexHeaderFailsFast)
{
    const std::string reason =
        timedReason("binary PLY, 10^9 vertices", writeFile("billion-binary.ply", binaryPly(1000000000)));
    EXPECT_TRUE(contains(reason, "claims 1000000000 'vertex' elements")) << reason;
}

TEST(ModelImportErrors, offBillionVertexHeaderFailsFast)
{
    const std::string path =
        writeFile("billion.off", "OFF\n1000000000 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const std::string reason = timedReason("OFF, 10^9 vertices and faces", path);
    EXPECT_TRUE(contains(reason, "claims 1000000000 vertices")) << reason;
}

TEST(ModelImportErrors, stlBinaryBillionTriangleHeaderFailsFast)
{
    const std::string reason =
        timedReason("binary STL, 10^9 triangles", writeFile("billion.stl", binaryStl(1000000000, 2)));
    EXPECT_TRUE(contains(reason, "claims 1000000000 triangles")) << reason;
}

TEST(ModelImportErrors, stlTriangleCountThatOnlyFitsAfter32BitWrapIsRejected)
{
    // 85899346 × 50 + 84 = 2^32 + 88: a 32-bit size check sees an 88-byte file as whole.
    std::string s = binaryStl(85899346, 0);
    s += std::string(4, '\0');
    ASSERT_EQ(s.size(), 88u);
    const std::string reason = timedReason("binary STL, 32-bit wrapped count", writeFile("wrap.stl", s));
    EXPECT_TRUE(contains(reason, "claims 85899346 triangles")) << reason;
}

TEST(ModelImportErrors, cancelAtTheFirstProgressCall)
{
    ImportOptions o;
    int calls = 0;
    o.progress = [&](float) {
        ++calls;
        return false;
    };
    EXPECT_EQ(reasonOf(kModels + "tetra.obj", o), "cancelled");
    EXPECT_EQ(calls, 1) << "no call after the one that cancelled";
}

TEST(ModelImportErrors, cancelHalfWay)
{
    ImportOptions o;
    o.progress = [](float f) { return f < 0.5f; };
    EXPECT_EQ(reasonOf(kGlmark + "bunny.obj", o), "cancelled");
}

TEST(ModelImportErrors, throwingProgressCallbackCancels)
{
    ImportOptions o;
    o.progress = [](float f) -> bool {
        if (f > 0.2f)
            throw std::runtime_error("callback failed");
        return true;
    };
    EXPECT_EQ(reasonOf(kModels + "tetra.obj", o), "cancelled");
}

TEST(ModelImport, supportedExtensionsAreReported)
{
    EXPECT_TRUE(core::isModelFileSupported("a/b/Model.OBJ"));
    EXPECT_TRUE(core::isModelFileSupported("x.glb"));
    EXPECT_FALSE(core::isModelFileSupported("x.xyz"));
    EXPECT_FALSE(core::isModelFileSupported("noext"));
    EXPECT_TRUE(contains(core::supportedModelExtensions(), "*.ply"));
}

TEST(ModelImportErrors, plyHeaderWithoutEndHeader)
{
    const std::string path = writeFile("no-end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"
                                                     "property float x\n0 0 0\n");
    EXPECT_TRUE(contains(reasonOf(path), "no end_header")) << reasonOf(path);
}

// Two PLY files found by fuzz_model_import that Assimp 5.2.5 reads forever: each has a control
// character in its header ("end_header\v1 1 1", NUL bytes), which Assimp does not take as a word
// separator. The pre-check refuses them, naming the line and column.
TEST(ModelImportErrors, plyHeaderWithAControlCharacterIsRefusedBeforeAssimpSpinsOnIt)
{
    // The first one also repeats "element vertex" (line 6), which is found before its NUL
    // (line 11, column 7).
    const std::string first = reasonOf(kModels + "hang-control-character-1.ply");
    EXPECT_TRUE(contains(first, "PLY header line 6: a second element 'vertex'")) << first;
    std::string nulOnly = readFile(kModels + "hang-control-character-1.ply");
    for (std::string::size_type at; (at = nulOnly.find("element vertex 4\n", 80)) != std::string::npos;)
        nulOnly.erase(at, 17);
    const std::string nul = reasonOf(writeFile("nul-in-header.ply", nulOnly));
    EXPECT_TRUE(contains(nul, "control character 0x00")) << nul;
    // The second one's first line is "ply=", refused before its NUL and \v are reached.
    const std::string second = reasonOf(kModels + "hang-control-character-2.ply");
    EXPECT_TRUE(contains(second, "PLY header line 1 is 'ply=', not 'ply'")) << second;
    const std::string vt = writeFile("vt.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                               "property float x\nend_header\v1\n");
    EXPECT_TRUE(contains(reasonOf(vt), "line 5, column 11: control character 0x0b")) << reasonOf(vt);
}

// Found by fuzz_model_import (minimised to 233 bytes): a second element of the same name
// together with an unknown property type makes Assimp 5.2.5 free an invalid pointer.
TEST(ModelImportErrors, plyDuplicateElementOrUnknownTypeIsRefusedBeforeAssimpCorruptsItsHeap)
{
    const std::string found = reasonOf(kModels + "heap-corruption-duplicate-element.ply");
    EXPECT_TRUE(contains(found, "PLY header line 9: a second element 'vertex'")) << found;

    std::string text = readFile(kModels + "tetra-ascii.ply");
    std::string unknown = text;
    unknown.replace(unknown.find("property float y"), 16, "property flaot y");
    EXPECT_TRUE(
        contains(reasonOf(writeFile("unknown-type.ply", unknown)), "'flaot' is not a PLY property type"));
    std::string unknownList = text;
    const std::string list = "property list uchar int vertex_indices";
    unknownList.replace(unknownList.find(list), list.size(), "property list uchar integer vertex_indices");
    EXPECT_TRUE(contains(reasonOf(writeFile("unknown-list-type.ply", unknownList)),
                         "'integer' is not a PLY property type"));
    // Every type name of the format is known (the sized names too).
    std::string sized = text;
    sized.replace(sized.find(list), list.size(), "property list uint8 int32 vertex_indices");
    for (const char *axis : {"x", "y", "z"}) {
        const std::string from = std::string("property float ") + axis;
        sized.replace(sized.find(from), from.size(), std::string("property float32 ") + axis);
    }
    expectTetrahedron(writeFile("sized-types.ply", sized));
}

TEST(ModelImportErrors, plyFirstLineMustBeExactlyPly)
{
    const std::string path = writeFile("ply-eq.ply", "ply=\nformat ascii 1.0\nelement vertex 3\n"
                                                     "property float x\nend_header\n0\n0\n0\n");
    EXPECT_TRUE(contains(reasonOf(path), "not 'ply'")) << reasonOf(path);
}

TEST(ModelImport, plyCommentInUtf8StillLoads)
{
    std::string text = readFile(kModels + "tetra-ascii.ply");
    const size_t afterFormatLine = text.find('\n', text.find("format")) + 1;
    text.insert(afterFormatLine, "comment caf\xc3\xa9 \ttab\r\n");
    const std::string path = writeFile("utf8-comment.ply", text);
    expectTetrahedron(path);
}

TEST(ModelImportErrors, gltfAccessorBeyondItsBufferFailsFast)
{
    std::string text = readFile(kModels + "tetra.gltf");
    const std::string from = "\"count\": 4,";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "\"count\": 1000000000,");
    const std::string reason = timedReason("glTF, accessor of 10^9 vertices", writeFile("huge.gltf", text));
    EXPECT_TRUE(contains(reason, "Assimp: ")) << reason;
}

TEST(ModelImportErrors, colladaHugePolylistCountFailsFast)
{
    std::string text = readFile(kModels + "tetra.dae");
    const std::string from = "polylist count=\"4\"";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "polylist count=\"1000000000\"");
    const std::string reason = timedReason("Collada, polylist of 10^9 faces", writeFile("huge.dae", text));
    EXPECT_TRUE(contains(reason, "Assimp: ")) << reason;
}

TEST(ModelImport, environmentOverridesTheCaps)
{
    ASSERT_EQ(::setenv("PHONG_MAX_MODEL_MIB", "3", 1), 0);
    ASSERT_EQ(::setenv("PHONG_MAX_MODEL_TRIANGLES", "1234", 1), 0);
    const ImportOptions o;
    EXPECT_EQ(o.maxFileBytes, 3u * 1024u * 1024u);
    EXPECT_EQ(o.maxTriangles, 1234u);
    ASSERT_EQ(::setenv("PHONG_MAX_MODEL_MIB", "zero", 1), 0);  // not a positive number: ignored
    EXPECT_EQ(ImportOptions().maxFileBytes, core::kDefaultMaxModelFileBytes);
    ::unsetenv("PHONG_MAX_MODEL_MIB");
    ::unsetenv("PHONG_MAX_MODEL_TRIANGLES");
    EXPECT_EQ(ImportOptions().maxTriangles, core::kDefaultMaxModelTriangles);
}

TEST(ModelImportErrors, offFilesThatCrashAssimpsReaderAreRejected)
{
    // Found by fuzzing: Assimp 5.2.5's own OFF reader segfaults on these bytes.
    const std::string path = writeFile("crash.off", "1 1 1\n1-1-1\n-\n-");
    const auto r = importModel(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line 2");
    EXPECT_TRUE(contains(r.error().reason, "OFF vertex needs 3 numbers")) << r.error().message();
}

TEST(ModelImport, offFaceWithMoreThanNineCornersBecomesAFan)
{
    // A regular 12-gon in the XY plane: Assimp's reader would drop it (more than 9 corners).
    std::string off = "OFF\n12 1 0\n";
    for (int i = 0; i < 12; ++i)
        off += std::to_string(std::cos(i * M_PI / 6)) + " " + std::to_string(std::sin(i * M_PI / 6)) + " 0\n";
    off += "12 0 1 2 3 4 5 6 7 8 9 10 11\n";
    auto r = importModel(writeFile("dodecagon.off", off));
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value().mesh.triangleCount(), 10u);
    for (const glm::vec3 &n : r.value().mesh.normals)
        EXPECT_NEAR(n.z, 1.0f, 1e-5f) << "counter-clockwise seen from +Z";
}

TEST(ModelImport, noffKeepsItsNormalsAnd4offDividesByW)
{
    auto n = importModel(writeFile("normals.off", "NOFF\n3 1 0\n0 0 0 0 1 0\n1 0 0 0 1 0\n"
                                                  "0 1 0 0 1 0\n3 0 1 2\n"));
    ASSERT_TRUE(n.ok()) << n.error().message();
    for (const glm::vec3 &v : n.value().mesh.normals)
        EXPECT_NEAR(v.y, 1.0f, 1e-6f) << "the file's normals, not generated ones";
    auto h = importModel(writeFile("homogeneous.off", "4OFF\n3 1 0\n0 0 0 2\n4 0 0 2\n0 4 0 2\n"
                                                      "3 0 1 2\n"));
    ASSERT_TRUE(h.ok()) << h.error().message();
    EXPECT_NEAR(h.value().boundsMax.x, 2.0, 1e-6);
    EXPECT_NEAR(h.value().boundsMax.y, 2.0, 1e-6);
}

TEST(ModelImportErrors, plyAsciiListCountBeyondTheFileFailsFast)
{
    // Found by fuzzing: Assimp allocates the list (30200043003 wraps to 135 million entries)
    // and fills it for seconds before failing.
    std::string text = readFile(kModels + "tetra-ascii.ply");
    const std::string from = "3 1 3 2";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "30200043003 1 3 2");
    const std::string reason =
        timedReason("ASCII PLY, list of 3*10^10 entries", writeFile("long-list.ply", text));
    EXPECT_TRUE(contains(reason, "PLY element 'face' #3: a list of 30200043003 entries")) << reason;
}

TEST(ModelImportErrors, plyBinaryListCountBeyondTheFileFailsFast)
{
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\n"
                    "property list int int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i)
        put<float>(s, float(i % 2));
    put<std::int32_t>(s, 2000000000);
    for (int i = 0; i < 3; ++i)
        put<std::int32_t>(s, i);
    const std::string reason =
        timedReason("binary PLY, list of 2*10^9 entries", writeFile("long-list-binary.ply", s));
    EXPECT_TRUE(contains(reason, "a list of 2000000000 entries runs past the end")) << reason;
}

TEST(ModelImportErrors, colladaPolylistWithoutVcountIsRefusedBeforeAssimpReadsANullPointer)
{
    // Found by fuzz_model_import: Assimp 5.2.5 segfaults on a <polylist> without <vcount>.
    std::string text = readFile(kModels + "tetra.dae");
    const std::string vcount = "          <vcount>3 3 3 3 </vcount>\n";
    ASSERT_NE(text.find(vcount), std::string::npos);
    text.erase(text.find(vcount), vcount.size());
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("<polylist")), '\n');
    const auto r = importModel(writeFile("no-vcount.dae", text));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line " + std::to_string(line));
    EXPECT_EQ(r.error().reason, "Collada <polylist> has no <vcount>");
}

TEST(ModelImportErrors, colladaLetterInAnIndexListFailsFast)
{
    // Found by fuzzing: Assimp's <p> reader never moves past a letter and grows without end.
    std::string text = readFile(kModels + "tetra.dae");
    const std::string from = "<p>0 1 2 ";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "<p>0 G 2 ");
    const std::string path = writeFile("letter-in-p.dae", text);
    const auto r = importModel(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where.rfind("line ", 0), 0u);
    EXPECT_TRUE(contains(r.error().reason, "<p> index list holds 'G'")) << r.error().message();
    timedReason("Collada, letter in <p>", path);
}

TEST(ModelImportErrors, gltfNestedTooDeepIsRejectedBeforeAssimp)
{
    // Assimp's recursive JSON parser overflows the stack on this (checked: a segfault).
    std::string text = readFile(kModels + "tetra.gltf");
    const std::string from = "\"asset\": {";
    ASSERT_NE(text.find(from), std::string::npos);
    text.insert(text.find(from) + from.size(),
                "\"extras\": " + std::string(200000, '[') + std::string(200000, ']') + ",");
    const std::string reason = timedReason("glTF, 200000 nested arrays", writeFile("deep.gltf", text));
    EXPECT_TRUE(contains(reason, "nests deeper than 1024 levels")) << reason;
}

TEST(ModelImportErrors, glbWithBrokenJsonFailsFast)
{
    // Found by fuzzing: with neither glTF reader willing, Assimp asks every other reader, and
    // one spent 1.7 s and 760 MB on it.
    std::string s = glb();
    const size_t at = s.find("\"scene\"");
    ASSERT_NE(at, std::string::npos);
    s.replace(at, 7, "163879\"");
    const std::string reason = timedReason("GLB, broken JSON", writeFile("broken-json.glb", s));
    EXPECT_TRUE(contains(reason, "glTF JSON is not valid (at byte")) << reason;
}

TEST(ModelImportErrors, gltfWithoutAssetVersion)
{
    std::string text = readFile(kModels + "tetra.gltf");
    const std::string from = "\"version\": \"2.0\"";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "\"version\": \"3.0\"");
    EXPECT_TRUE(contains(reasonOf(writeFile("v3.gltf", text)), "asset.version must be"));
}

TEST(ModelImportErrors, glbHeaderLongerThanTheFile)
{
    std::string s = glb();
    s.resize(s.size() - 8);
    EXPECT_TRUE(contains(reasonOf(writeFile("short.glb", s)), "GLB header says"));
}

// Deep nesting: Assimp recurses, and each of these overflowed its stack (a segfault) before
// the depth checks.
TEST(ModelImportErrors, colladaNodesNestedTooDeep)
{
    std::string text = readFile(kModels + "tetra.dae");
    const size_t at = text.find('>', text.find("<visual_scene")) + 1;
    text.insert(at, [] {
        std::string s;
        for (int i = 0; i < 100000; ++i)
            s += "<node>";
        for (int i = 0; i < 100000; ++i)
            s += "</node>";
        return s;
    }());
    const std::string reason = timedReason("Collada, 100000 nested nodes", writeFile("deep.dae", text));
    EXPECT_TRUE(contains(reason, "XML nests deeper than 1024 levels")) << reason;
}

TEST(ModelImportErrors, fbxScopesNestedTooDeep)
{
    std::string text = readFile(kModels + "tetra.fbx");
    const std::string from = "FBXHeaderExtension:  {";
    ASSERT_NE(text.find(from), std::string::npos);
    std::string deep;
    for (int i = 0; i < 100000; ++i)
        deep += "\nA: {";
    deep += std::string(100000, '}');
    text.insert(text.find(from) + from.size(), deep);
    const std::string reason = timedReason("ASCII FBX, 100000 nested scopes", writeFile("deep.fbx", text));
    EXPECT_TRUE(contains(reason, "FBX scopes nest deeper than 1024 levels")) << reason;
}

// fuzz_model_import found `C: "OO", 1000003, 1000003` (a model its own parent): Assimp 5.2.5
// follows connections recursively from the root and overflows its stack.
TEST(ModelImportErrors, fbxConnectionCycleIsRefusedBeforeAssimpRecursesForever)
{
    const std::string text = readFile(kModels + "tetra.fbx");
    const std::string link = "C: \"OO\", 1000002, 1000003";
    const size_t at = text.find(link);
    ASSERT_NE(at, std::string::npos);
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');

    std::string selfLoop = text;
    selfLoop.replace(at, link.size(), "C: \"OO\", 1000003, 1000003");
    const auto r = importModel(writeFile("self-loop.fbx", selfLoop));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line " + std::to_string(line));
    EXPECT_TRUE(contains(r.error().reason, "FBX connections form a cycle")) << r.error().reason;

    // A longer cycle through the root's child: 1000003 -> 1000001 -> 1000003.
    std::string twoCycle = text;
    twoCycle.replace(at, link.size(), "C: \"OO\", 1000003, 1000001");
    EXPECT_TRUE(contains(reasonOf(writeFile("two-cycle.fbx", twoCycle)), "FBX connections form a cycle"));

    // FBX 6 spelling, quoted names.
    std::string fbx6 = text;
    fbx6.replace(at, link.size(), "Connect: \"OO\", \"Model::a\", \"Model::a\"");
    EXPECT_TRUE(contains(reasonOf(writeFile("fbx6-loop.fbx", fbx6)), "FBX connections form a cycle"));
}

TEST(ModelImportErrors, gltfNodeChainTooDeep)
{
    std::string nodes;
    for (int i = 0; i < 20000; ++i)
        nodes += "{\"children\":[" + std::to_string(i + 1) + "]},";
    nodes += "{\"mesh\":0}";
    std::string text = readFile(kModels + "tetra.gltf");
    const size_t b = text.find("\"nodes\"", text.find("\"nodes\"") + 1);  // not the scene's
    const size_t e = text.find("\n ]", b);  // the end of the top-level array (1-space indent)
    ASSERT_TRUE(b != std::string::npos && e != std::string::npos);
    text.replace(b, e + 3 - b, "\"nodes\": [" + nodes + "]");
    const std::string reason = timedReason("glTF, chain of 20000 nodes", writeFile("chain.gltf", text));
    EXPECT_TRUE(contains(reason, "node hierarchy is deeper than 1024 levels")) << reason;
}
