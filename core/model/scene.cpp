#include "core/model/scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace core {

glm::dmat4 modelMatrix(const Transform &t)
{
    glm::dmat4 m(1.0);
    m = glm::translate(m, t.translate);
    m = glm::rotate(m, glm::radians(t.rotateDeg.z), Vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotateDeg.y), Vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotateDeg.x), Vec3(1, 0, 0));
    m = glm::scale(m, t.scale);
    return m;
}

glm::dmat3 normalMatrix(const glm::dmat4 &model)
{
    return glm::transpose(glm::inverse(glm::dmat3(model)));
}

glm::dmat4 viewMatrix(const Camera &c)
{
    return glm::lookAt(c.eye, c.target, c.up);
}

glm::dmat4 projectionMatrix(const Camera &c, double aspect, double zNear, double zFar)
{
    return glm::perspective(glm::radians(c.fovYDeg), aspect, zNear, zFar);
}

Scene defaultScene()
{
    Scene s;
    Light ambient;
    ambient.type = LightType::Ambient;
    ambient.name = "ambient";
    ambient.intensity = Color(0.2);
    Light key;
    key.type = LightType::Point;
    key.name = "key";
    key.position = Vec3(2.0, 2.0, 3.0);
    key.intensity = Color(1.0);
    s.lights = {ambient, key};

    Object ball;
    ball.name = "ball";
    ball.geometry.kind = GeometryKind::Sphere;
    ball.geometry.segments = 64;
    ball.material.name = "red plastic";
    ball.material.ka = Color(0.1, 0.0, 0.0);
    ball.material.kd = Color(0.6, 0.05, 0.05);
    ball.material.ks = Color(0.5, 0.5, 0.5);
    ball.material.shininess = 32.0;
    s.objects = {ball};
    return s;
}

} // namespace core
