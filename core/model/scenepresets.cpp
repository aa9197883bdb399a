#include "core/model/scenepresets.h"

namespace core {

namespace {

Material matte(std::string name, Color kd)
{
    Material m;
    m.name = std::move(name);
    m.ka = kd;  // an ambient light then stands for light reflected with the wall's own albedo
    m.kd = kd;
    m.ks = Color(0.0);
    m.shininess = 1.0;
    return m;
}

Object wall(std::string name, Vec3 translate, Vec3 rotateDeg, Material m)
{
    Object o;
    o.name = std::move(name);
    o.geometry.kind = GeometryKind::Plane;
    o.transform.translate = translate;
    o.transform.rotateDeg = rotateDeg;
    o.material = std::move(m);
    return o;
}

}  // namespace

Scene cornellBoxScene()
{
    Scene s;
    s.camera.eye = Vec3(0.0, 0.0, 3.6);
    s.camera.target = Vec3(0.0, 0.0, 0.0);
    s.camera.up = Vec3(0.0, 1.0, 0.0);
    s.camera.fovYDeg = 40.0;
    s.background = Color(0.0);
    s.encoding = Encoding::Srgb;
    s.illumination.model = IlluminationModel::Global;
    s.illumination.bounces = 4;
    s.illumination.environment = Color(0.0);

    Light ambient;
    ambient.type = LightType::Ambient;
    ambient.name = "ambient (the local stand-in)";
    ambient.enabled = false;
    ambient.intensity = Color(0.25);
    Light lamp;
    lamp.type = LightType::Point;
    lamp.name = "lamp";
    lamp.position = Vec3(0.0, 0.85, 0.1);
    lamp.intensity = Color(0.9);
    lamp.attenuation = Vec3(1.0, 0.0, 0.0);
    lamp.radius = 0.12;
    lamp.shadows = true;
    s.lights = {ambient, lamp};

    const Color white(0.73, 0.73, 0.73), red(0.65, 0.06, 0.05), green(0.12, 0.45, 0.09);
    // The unit plane is y = 0 facing +Y; each wall is it turned to face the room's inside.
    s.objects = {
        wall("floor", Vec3(0.0, -1.0, 0.0), Vec3(0.0), matte("white", white)),
        wall("ceiling", Vec3(0.0, 1.0, 0.0), Vec3(180.0, 0.0, 0.0), matte("white", white)),
        wall("back wall", Vec3(0.0, 0.0, -1.0), Vec3(90.0, 0.0, 0.0), matte("white", white)),
        wall("red wall", Vec3(-1.0, 0.0, 0.0), Vec3(0.0, 0.0, -90.0), matte("red", red)),
        wall("green wall", Vec3(1.0, 0.0, 0.0), Vec3(0.0, 0.0, 90.0), matte("green", green)),
    };
    Object box;
    box.name = "tall box";
    box.geometry.kind = GeometryKind::Cube;
    box.transform.translate = Vec3(-0.35, -0.4, -0.35);
    box.transform.rotateDeg = Vec3(0.0, 18.0, 0.0);
    box.transform.scale = Vec3(0.3, 0.6, 0.3);
    box.material = matte("white", white);
    Object ball;
    ball.name = "ball";
    ball.geometry.kind = GeometryKind::Sphere;
    ball.geometry.segments = 64;
    ball.transform.translate = Vec3(0.4, -0.65, 0.25);
    ball.transform.scale = Vec3(0.35);
    ball.material = matte("white", white);
    s.objects.push_back(box);
    s.objects.push_back(ball);
    return s;
}

const std::vector<ScenePreset> &scenePresets()
{
    static const std::vector<ScenePreset> presets = {
        {"Default", "A red plastic ball on a floor under a soft key light: the editor's start scene.",
         &defaultScene},
        {"Ball", "A red plastic ball under a point light, nothing else: the lecture's first picture.",
         &ballScene},
        {"Cornell box", "Global illumination: the red and green walls bleed colour onto the white floor and box.",
         &cornellBoxScene},
    };
    return presets;
}

}  // namespace core
