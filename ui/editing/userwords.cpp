#include "ui/editing/userwords.h"

#include "core/model/lighttypes.h"

#include <QCoreApplication>
#include <QRegularExpression>

namespace ui {

namespace {

QString tr(const char *text)
{
    return QCoreApplication::translate("ui::UserWords", text);
}

/// "Ambient light", "Point light", …: the light-type table's name, capitalised (so a new type
/// needs no case here).
QString typeName(core::LightType type)
{
    const std::string_view name = core::lightTypeInfo(type).name;
    QString word = QString::fromLatin1(name.data(), qsizetype(name.size()));
    if (!word.isEmpty())
        word[0] = word[0].toUpper();
    return tr("%1 light").arg(word);
}

/// A field's name, else the key itself.
QString fieldName(const QString &field)
{
    const QString words = fieldWords(field);
    return words.isEmpty() ? field : words;
}

}  // namespace

QString fieldWords(const QString &key)
{
    // Every key the scene reader reads (core::sceneFieldKeys(); tests/editing/userwords_test).
    static const std::pair<const char *, const char *> names[] = {
        {"format", "file format"},
        {"version", "format version"},
        {"camera", "camera"},
        {"shading", "shading"},
        {"reflection", "reflection model"},
        {"interpolation", "interpolation"},
        {"output", "output"},
        {"encoding", "output encoding"},
        {"lights", "lights"},
        {"objects", "objects"},
        {"type", "light type"},
        {"intensity", "intensity I"},
        {"position", "position"},
        {"direction", "direction"},
        {"attenuation", "attenuation (a, b, c)"},
        {"cutoffDeg", "cone cutoff angle"},
        {"exponent", "spot exponent"},
        {"enabled", "on/off"},
        {"name", "name"},
        {"ka", "ambient k_a"},
        {"kd", "diffuse k_d"},
        {"ks", "specular k_s"},
        {"shininess", "shininess α"},
        {"material", "material"},
        {"translate", "position"},
        {"rotateDeg", "rotation"},
        {"scale", "scale"},
        {"segments", "sphere segments"},
        {"creaseAngleDeg", "crease angle of a model without normals"},
        {"eye", "camera position"},
        {"target", "camera target"},
        {"up", "camera up direction"},
        {"fovYDeg", "field of view"},
        {"background", "background colour"},
        {"radius", "light radius"},
        {"shadows", "shadows on/off"},
        {"angularDiameterDeg", "sun's angular diameter"},
        {"km", "mirror k_m"},
        {"kdMap", "diffuse map"},
        {"ksMap", "specular map"},
        {"geometry", "geometry"},
        {"builtin", "shape"},
        {"file", "model file"},
        {"transform", "transform"},
        {"castsShadows", "casts shadows"},
        {"illumination", "illumination"},
        {"model", "illumination model"},
        {"bounces", "bounces"},
        {"environment", "environment radiance"},
        {"lookAt", "aim at"},
        {"object", "object aimed at"},
        {"point", "point aimed at"},
        {"views", "saved views"},
    };
    for (const auto &[field, name] : names)
        if (key == QLatin1String(field))
            return tr(name);
    return {};
}

QString lightLabel(const core::Scene &scene, int index)
{
    if (index < 0 || index >= int(scene.lights.size()))
        return tr("Light %1").arg(index + 1);
    const core::Light &light = scene.lights[size_t(index)];
    if (!light.name.empty())
        return QString::fromStdString(light.name);
    int number = 0;
    for (int i = 0; i <= index; ++i)
        number += scene.lights[size_t(i)].type == light.type;
    return tr("%1 %2").arg(typeName(light.type)).arg(number);
}

QString objectLabel(const core::Scene &scene, int index)
{
    if (index >= 0 && index < int(scene.objects.size()) && !scene.objects[size_t(index)].name.empty())
        return QString::fromStdString(scene.objects[size_t(index)].name);
    return tr("Object %1").arg(index + 1);
}

QString describeScenePath(const std::string &path, const core::Scene &scene)
{
    const QString p = QString::fromStdString(path);
    static const QRegularExpression indexed(QStringLiteral(R"(^(lights|objects)\[(\d+)\](?:\.(.*))?$)"));
    const QRegularExpressionMatch m = indexed.match(p);
    if (m.hasMatch()) {
        const bool isLight = m.captured(1) == QLatin1String("lights");
        const int index = m.captured(2).toInt();
        const QString owner = isLight ? tr("light \"%1\"").arg(lightLabel(scene, index))
                                      : tr("object \"%1\"").arg(objectLabel(scene, index));
        QString rest = m.captured(3);
        if (rest.isEmpty())
            return owner;
        // "material.shininess" → shininess α; "transform.scale" → scale; "[2]" → component.
        static const QRegularExpression component(QStringLiteral(R"(\[(\d)\]$)"));
        QString which;
        if (const QRegularExpressionMatch c = component.match(rest); c.hasMatch()) {
            const int k = c.captured(1).toInt();
            which = QStringLiteral(" ") + QString(QLatin1Char("xyz"[std::min(k, 2)]));
            rest.chop(c.capturedLength());
        }
        const QString field = rest.section(QLatin1Char('.'), -1);
        return tr("%1: %2").arg(owner, fieldName(field) + which);
    }
    // "camera.eye", "shading.reflection", "illumination.bounces", "background".
    return fieldName(p.section(QLatin1Char('.'), -1));
}

QString describeProblem(const std::string &path, const std::string &reason, const core::Scene &scene)
{
    const QString why = QString::fromStdString(reason);
    if (path.empty())
        return why;
    return tr("%1: %2").arg(describeScenePath(path, scene), why);
}

}  // namespace ui
