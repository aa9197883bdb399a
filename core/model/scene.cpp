#include "core/model/scene.h"

#include "core/model/scaledvector.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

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
    // glm::lookAt squares the components of up and of target − eye: fine between 1e-150 and
    // 1e150 (and bit-identical to every earlier result there), ∞ or 0 beyond. The contract
    // allows any finite camera, so outside that range the basis is built with scaling.
    const double hi = std::max({maxAbsComponent(c.eye), maxAbsComponent(c.target), maxAbsComponent(c.up)});
    const double upMin = maxAbsComponent(c.up);
    const double fMin = maxAbsComponent(c.target - c.eye);
    if (hi < 1e150 && upMin > 1e-150 && fMin > 1e-150)
        return glm::lookAt(c.eye, c.target, c.up);
    const glm::dvec3 f = unitDirection(c.eye, c.target);
    const glm::dvec3 s = scaledNormalize(glm::cross(f, scaledNormalize(c.up)));
    const glm::dvec3 u = glm::cross(s, f);
    glm::dmat4 m(1.0);
    m[0][0] = s.x;
    m[1][0] = s.y;
    m[2][0] = s.z;
    m[0][1] = u.x;
    m[1][1] = u.y;
    m[2][1] = u.z;
    m[0][2] = -f.x;
    m[1][2] = -f.y;
    m[2][2] = -f.z;
    m[3][0] = -glm::dot(s, c.eye);
    m[3][1] = -glm::dot(u, c.eye);
    m[3][2] = glm::dot(f, c.eye);
    return m;
}

glm::dmat4 projectionMatrix(const Camera &c, double aspect, double zNear, double zFar)
{
    return glm::perspective(glm::radians(c.fovYDeg), aspect, zNear, zFar);
}

Scene ballScene()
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

Scene defaultScene()
{
    Scene s = ballScene();
    // Seen from above the floor, so that the floor and the ball's shadow are in the picture.
    s.camera.eye = Vec3(0.0, 2.0, 5.4);
    s.camera.target = Vec3(0.0, -0.35, 0.0);
    // The key light in view (above, right and in front of the ball, inside the default
    // frustum), a sphere of radius 0.25: a soft shadow under the ball, on the floor.
    Light &key = s.lights[1];
    key.position = Vec3(1.4, 1.5, 0.9);
    key.shadows = true;
    key.radius = 0.25;

    Object floor;
    floor.name = "floor";
    floor.geometry.kind = GeometryKind::Plane;
    floor.transform.translate = Vec3(0.0, -1.0, 0.0);  // the ball rests on it
    floor.transform.scale = Vec3(4.0);
    floor.material.name = "grey matte";
    floor.material.ka = Color(0.2);
    floor.material.kd = Color(0.5);
    floor.material.ks = Color(0.05);
    floor.material.shininess = 8.0;
    s.objects.push_back(floor);
    return s;
}

}  // namespace core
