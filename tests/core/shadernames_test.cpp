// One equation, written twice on purpose: core/model/phongshading.h (C++, the reference) and
// shaders/phongshading.glsl (GLSL). The GL tests hold their *results* equal; this test holds
// their *vocabulary* equal — the same building blocks under the same names, the lecture's
// material uniforms and the same formulas for r, h and n·l — so a rename or a rewrite on one
// side only fails here, without a GPU.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

std::string readSource(const std::string &relative)
{
    std::ifstream in(std::string(PHONG_SOURCE_DIR) + "/" + relative);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A function definition at the start of a line: "[inline] <return type> name(".
bool definesFunction(const std::string &source, const std::string &name)
{
    const std::regex definition("(^|\\n)(inline +)?[A-Za-z0-9_<>:]+ +" + name + "\\(");
    return std::regex_search(source, definition);
}

std::string withoutSpaces(std::string s)
{
    std::erase_if(s, [](char c) { return c == ' ' || c == '\t'; });
    return s;
}

const std::string kCpp = readSource("core/model/phongshading.h");
const std::string kGlsl = readSource("shaders/phongshading.glsl");

}  // namespace

TEST(ShaderNames, bothSourcesAreReadable)
{
    ASSERT_FALSE(kCpp.empty());
    ASSERT_FALSE(kGlsl.empty());
}

TEST(ShaderNames, cppAndGlslDefineTheSameBuildingBlocksOfTheEquation)
{
    for (const char *name :
         {"powContract", "powCosine", "oneMinusCos", "safeNormalize", "safeLength", "attenuationFactor",
          "spotInside", "spotFactor", "incidentLight", "faceForward", "shade", "clamp01", "srgbEncode"}) {
        EXPECT_TRUE(definesFunction(kCpp, name)) << name << " missing in phongshading.h";
        EXPECT_TRUE(definesFunction(kGlsl, name)) << name << " missing in phongshading.glsl";
    }
}

TEST(ShaderNames, glslMaterialUniformsUseTheLectureNames)
{
    // k_a reaches the shader folded with the ambient lights, as ambientTerm = k_a ⊙ ΣI_a
    // (core::ambientTerm); baked programs declare the same names as constants.
    for (const char *line : {"uniform vec3 kd;", "uniform vec3 ks;", "uniform float alpha;",
                             "uniform vec3 ambientTerm;", "const vec3 kd = BAKED_KD;",
                             "const vec3 ks = BAKED_KS;", "const float alpha = BAKED_ALPHA;"})
        EXPECT_NE(kGlsl.find(line), std::string::npos) << line;
}

TEST(ShaderNames, reflectionHalfVectorAndLambertCosineAreTheSameFormulaOnBothSides)
{
    const std::string cpp = withoutSpaces(kCpp);
    const std::string glsl = withoutSpaces(kGlsl);
    // r = 2(n·l)n − l
    EXPECT_NE(cpp.find("r=T(2)*nl*n-l;"), std::string::npos);
    EXPECT_NE(glsl.find("r=2.0*nl*n-l;"), std::string::npos);
    // h = normalize(l + v)
    EXPECT_NE(cpp.find("h=safeNormalize(l+v);"), std::string::npos);
    EXPECT_NE(glsl.find("h=safeNormalize(l+v);"), std::string::npos);
    // n·l
    EXPECT_NE(cpp.find("nl=glm::dot(n,l);"), std::string::npos);
    EXPECT_NE(glsl.find("nl=dot(n,l);"), std::string::npos);
}

TEST(ShaderNames, incidentLightHasTheSameFieldsAndTheSameFactorsOnBothSides)
{
    // core::IncidentLight and the GLSL struct: l, d, fatt, fspot, inCone (the cone's size lives in
    // the shadow plan on the GPU, shaders/shadows.glsl).
    const std::regex cppStruct("struct IncidentLight\\s*\\{([\\s\\S]*?)\\n\\};");
    std::smatch cm, gm;
    ASSERT_TRUE(std::regex_search(kCpp, cm, cppStruct));
    ASSERT_TRUE(std::regex_search(kGlsl, gm, cppStruct));
    const std::string cppFields = cm[1].str(), glslFields = gm[1].str();
    for (const char *field : {" l", " d", " fatt", " fspot", " inCone"}) {
        const std::regex declared(std::string("[A-Za-z0-9_<>]+") + field + " *[;{=]");
        EXPECT_TRUE(std::regex_search(cppFields, declared)) << field << " missing in core::IncidentLight";
        EXPECT_TRUE(std::regex_search(glslFields, declared)) << field << " missing in the GLSL IncidentLight";
    }
    // The factors come from the same functions, applied to the same l and d.
    const std::string cpp = withoutSpaces(kCpp);
    const std::string glsl = withoutSpaces(kGlsl);
    EXPECT_NE(cpp.find("e.l=safeNormalize(toLight);"), std::string::npos);
    EXPECT_NE(glsl.find("e.l=safeNormalize(toLight);"), std::string::npos);
    EXPECT_NE(cpp.find("e.d=safeLength(toLight);"), std::string::npos);
    EXPECT_NE(glsl.find("e.d=safeLength(toLight);"), std::string::npos);
    EXPECT_NE(cpp.find("e.fatt=attenuationFactor(light.attenuation,e.d);"), std::string::npos);
    EXPECT_NE(glsl.find("e.fatt=attenuationFactor(lights[i].attenuation,e.d);"), std::string::npos);
    EXPECT_NE(cpp.find("e.fspot=spotFactor("), std::string::npos);
    EXPECT_NE(glsl.find("e.fspot=spotFactor("), std::string::npos);
    // The visibility view derives l and d through it, not per light type.
    EXPECT_NE(glsl.find("IncidentLighte=incidentLight(i,p);"), std::string::npos);
    EXPECT_EQ(glsl.find("type=="), std::string::npos);
}

TEST(ShaderNames, textureLookupHasOneNameOnBothSides)
{
    // CONTRACT §6: core::textureAt (texturelookup.h) and its GLSL twin, and the material at a
    // point, materialAt; the GLSL reads the image's rows top first, so t = 1 − v.
    // The GLSL is in the fragment stage (phong.frag): it takes derivatives.
    const std::string cpp = readSource("core/model/texturelookup.h");
    const std::string frag = readSource("shaders/phong.frag");
    for (const char *name : {"textureAt", "materialAt"}) {
        EXPECT_TRUE(definesFunction(cpp, name)) << name << " missing in texturelookup.h";
        EXPECT_TRUE(definesFunction(frag, name)) << name << " missing in phong.frag";
    }
    EXPECT_NE(withoutSpaces(frag).find("vec2(uv.x,1.0-uv.y)"), std::string::npos);
}

TEST(ShaderNames, theShadowCodeAsksTheLightConeAndNamesNoShape)
{
    // The light's cone C (CONTRACT §4) has one home per language: core::LightCone, coneKindOf,
    // shadowProjection, shadowSize and lightSamplePoint in phongshading.h; withinLight,
    // coneSinHalfAngle and coneCutBy in phongshading.glsl. The shadow tracer, the shadow plan
    // and shadows.glsl ask them, so a light of a new shape does not touch those three files.
    for (const char *name : {"coneKindOf", "shadowProjection", "shadowSize", "lightSamplePoint"})
        EXPECT_TRUE(definesFunction(kCpp, name)) << name << " missing in phongshading.h";
    const std::string cpp = withoutSpaces(kCpp);
    for (const char *op : {"Treach(", "TmaxReach()", "TnearPlane()", "boolwithinHalfSpace(", "boolapartFrom(",
                           "boolcircular()", "V3<T>spiral(", "TsinHalfAngle="})
        EXPECT_NE(cpp.find(op), std::string::npos) << op << " missing in core::LightCone";
    for (const char *name : {"withinLight", "coneSinHalfAngle", "coneCutBy"})
        EXPECT_TRUE(definesFunction(kGlsl, name)) << name << " missing in phongshading.glsl";

    const std::string tracer = readSource("core/cpu/shadows.cpp");
    const std::string plan = readSource("core/view/shadowplan.cpp");
    const std::string shadowsGlsl = withoutSpaces(readSource("shaders/shadows.glsl"));
    ASSERT_FALSE(tracer.empty());
    ASSERT_FALSE(plan.empty());
    for (const std::string *source : {&tracer, &plan})
        for (const char *shape : {"ConeKind::Sphere", "ConeKind::Disc", "LightType::", "kFieldPosition",
                                  "kFieldRadius", "kFieldAngularDiameter", "light.radius",
                                  "angularDiameterDeg", "directional"})
            EXPECT_EQ(source->find(shape), std::string::npos)
                << shape << (source == &tracer ? " in core/cpu/shadows.cpp" : " in core/view/shadowplan.cpp");
    for (const char *call : {"withinLight(", "coneSinHalfAngle(", "coneCutBy("})
        EXPECT_NE(shadowsGlsl.find(call), std::string::npos) << call << " not called by shadows.glsl";
    for (const char *shape : {"sqrt(1.0+size*size)", "sqrt(1.0+sub*sub)", "d<=size", "size/d"})
        EXPECT_EQ(shadowsGlsl.find(shape), std::string::npos) << shape << " in shadows.glsl";
}
