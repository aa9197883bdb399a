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

/// The panels' names of a field (last path component), the lecture's symbols included.
QString fieldName(const QString &field)
{
    static const std::pair<const char *, const char *> names[] = {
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
        {"eye", "camera position"},
        {"target", "camera target"},
        {"up", "camera up direction"},
        {"fovYDeg", "field of view"},
        {"background", "background colour"},
        {"radius", "light radius"},
    };
    for (const auto &[key, name] : names)
        if (field == QLatin1String(key))
            return tr(name);
    return field;
}

}  // namespace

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
    if (p.startsWith(QLatin1String("camera.")))
        return fieldName(p.mid(7));
    if (p.startsWith(QLatin1String("shading.")) || p.startsWith(QLatin1String("output.")))
        return p.section(QLatin1Char('.'), -1);
    return fieldName(p);
}

QString describeProblem(const std::string &path, const std::string &reason, const core::Scene &scene)
{
    const QString why = QString::fromStdString(reason);
    if (path.empty())
        return why;
    return tr("%1: %2").arg(describeScenePath(path, scene), why);
}

}  // namespace ui
