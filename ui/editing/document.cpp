#include "ui/editing/document.h"

#include "core/io/materiallibrary.h"
#include "core/io/sceneio.h"
#include "core/model/lighttypes.h"
#include "core/model/names.h"
#include "core/model/validation.h"
#include "core/view/placement.h"
#include "core/view/scenebounds.h"
#include "ui/editing/inputfeedback.h"
#include "ui/editing/lightplacement.h"
#include "ui/editing/userwords.h"

#include <QUndoCommand>
#include <QUndoStack>

#include <algorithm>

namespace ui {

/// One undoable edit: the scene (and, for structural object edits, the File meshes) before and
/// after. Commands with the same non-empty key merge per the rules in document.h.
class SceneCommand : public QUndoCommand
{
public:
    using Meshes = core::MeshSet;  // shared with the document: a step holds no copy

    SceneCommand(Document *document, const QString &text, const QString &key, core::Scene before,
                 core::Scene after, Meshes meshesBefore, Meshes meshesAfter, qint64 timeMs) :
        QUndoCommand(text),
        m_document(document), m_key(key), m_before(std::move(before)), m_after(std::move(after)),
        m_meshesBefore(std::move(meshesBefore)), m_meshesAfter(std::move(meshesAfter)), m_timeMs(timeMs)
    { }

    // Every SceneCommand has the same id so QUndoStack offers each push to mergeWith, which
    // decides by key, interaction and time.
    int id() const override { return 1; }
    void redo() override { m_document->applyState(m_after, m_meshesAfter); }
    void undo() override { m_document->applyState(m_before, m_meshesBefore); }

    bool mergeWith(const QUndoCommand *other) override
    {
        const auto *o = static_cast<const SceneCommand *>(other);
        if (m_key.isEmpty() || o->m_key != m_key || m_document->m_mergeTarget != this)
            return false;
        if (m_meshesAfter || o->m_meshesAfter)
            return false;  // structural edits are single steps
        const bool interacting = m_document->m_interactionKey == m_key;
        if (!interacting && o->m_timeMs - m_timeMs > Document::kMergeWindowMs)
            return false;
        m_after = o->m_after;
        m_timeMs = o->m_timeMs;
        if (m_after == m_before)
            setObsolete(true);  // back where the step began: QUndoStack drops it
        return true;
    }

private:
    Document *m_document;
    QString m_key;
    core::Scene m_before;
    core::Scene m_after;
    Meshes m_meshesBefore;
    Meshes m_meshesAfter;
    qint64 m_timeMs;
};

namespace {

std::string typeName(core::LightType type)
{
    return std::string(core::lightTypeInfo(type).name);
}

/// A new object's name: the builtin's file-format word (core/model/names.h), "model" for a file.
std::string kindName(core::GeometryKind kind)
{
    const std::string_view name = core::nameOf(kind);
    return name.empty() ? std::string("model") : std::string(name);
}

bool inRange(int index, size_t count)
{
    return index >= 0 && size_t(index) < count;
}

/// The selection after removing element `removed` of `count`: the element that takes its
/// place, else the new last one; indices above it shift down.
int selectionAfterRemoval(int selected, int removed, int count)
{
    if (selected == removed)
        return std::min(removed, count - 2);
    return selected > removed ? selected - 1 : selected;
}

}  // namespace

Document::Document(QObject *parent) : QObject(parent), m_undoStack(new QUndoStack(this))
{
    m_clock.start();
    m_selectedObject = m_scene.objects.empty() ? -1 : 0;
    m_selectedLight = m_scene.lights.empty() ? -1 : 0;
    // Undo and redo close the current step: an edit after them never merges into an old one.
    connect(m_undoStack, &QUndoStack::indexChanged, this, [this] {
        if (!m_pushing)
            m_mergeTarget = nullptr;
    });
}

Document::~Document()
{
    // The stack's commands call back into the document only on undo/redo, never on deletion;
    // clearing first keeps that true while members are destroyed.
    m_undoStack->clear();
}

const core::MeshList &Document::objectMeshes() const
{
    static const core::MeshList none;
    return m_meshes ? *m_meshes : none;
}

void Document::setScene(const core::Scene &scene, const QString &filePath, core::MeshList objectMeshes)
{
    setSceneSharing(scene, filePath,
                    objectMeshes.empty() ? core::MeshSet()
                                         : std::make_shared<const core::MeshList>(std::move(objectMeshes)));
}

void Document::setSceneSharing(const core::Scene &scene, const QString &filePath, core::MeshSet objectMeshes)
{
    if (objectMeshes && objectMeshes->empty())
        objectMeshes.reset();
    // Meshes compare by identity; a new mesh set counts as a change whenever it is not the
    // one held (no meshes and no meshes: no change).
    if (scene == m_scene && filePath == m_filePath && objectMeshes == m_meshes)
        return;
    m_undoStack->clear();
    m_mergeTarget = nullptr;
    m_interactionKey.clear();
    m_scene = scene;
    m_filePath = filePath;
    m_meshes = std::move(objectMeshes);
    setSelectedObject(m_scene.objects.empty() ? -1 : 0);
    setSelectedLight(m_scene.lights.empty() ? -1 : 0);
    clampSelection();
    emit sceneReplaced();
    emit changed();
}

bool Document::resetToDefaults()
{
    const core::Scene defaults = core::defaultScene();
    if (defaults == m_scene && !m_meshes)
        return false;
    SceneCommand::Meshes meshes;
    if (m_meshes)
        meshes = std::make_shared<const core::MeshList>();
    if (!pushEdit(tr("Reset to defaults"), {}, defaults, meshes))
        return false;
    setSelectedObject(0);
    setSelectedLight(0);
    return true;
}

void Document::beginInteraction(const QString &mergeKey)
{
    // A new interaction is a new step even if the previous edit had the same key.
    m_mergeTarget = nullptr;
    m_interactionKey = mergeKey;
}

void Document::endInteraction()
{
    const bool wasOpen = !m_interactionKey.isEmpty();
    m_interactionKey.clear();
    m_mergeTarget = nullptr;
    if (wasOpen)
        emit interactionEnded();
}

bool Document::pushEdit(const QString &text, const QString &key, const core::Scene &edited,
                        core::MeshSet meshesAfter)
{
    // A spot with a lookAt follows its target in the same step, whichever of the two moved.
    core::Scene after = edited;
    core::aimAtLookAt(after, meshesAfter ? *meshesAfter : objectMeshes());
    if (after == m_scene && !meshesAfter)
        return false;
    if (const core::Result<void> valid = core::validateScene(after); !valid) {
        // Refused, and said so (in the panels' words) instead of silently keeping the value.
        InputFeedback::reportRejected(
            tr("Not applied: %1").arg(describeProblem(valid.error().where, valid.error().reason, after)));
        return false;
    }
    SceneCommand::Meshes meshesBefore;
    if (meshesAfter)  // the set held now, shared: undo puts back this very set
        meshesBefore = m_meshes ? m_meshes : std::make_shared<const core::MeshList>();
    const int index = m_undoStack->index();
    const QUndoCommand *previousTop = index > 0 ? m_undoStack->command(index - 1) : nullptr;
    auto *command = new SceneCommand(this, text, key, m_scene, after, std::move(meshesBefore),
                                     std::move(meshesAfter), m_clock.elapsed());
    const auto commandAddress = reinterpret_cast<quintptr>(command);
    m_pushing = true;
    m_undoStack->push(command);  // runs redo(): the scene is now `after`
    m_pushing = false;
    // Find out what push did: a new step (top is ours), a merge (top is the previous one) or a
    // merge that cancelled the step (it was dropped; nothing to merge into).
    const int newIndex = m_undoStack->index();
    const QUndoCommand *top = newIndex > 0 ? m_undoStack->command(newIndex - 1) : nullptr;
    if (reinterpret_cast<quintptr>(top) == commandAddress || (top && top == previousTop))
        m_mergeTarget = static_cast<const SceneCommand *>(top);
    else
        m_mergeTarget = nullptr;
    return true;
}

void Document::applyState(const core::Scene &scene, const core::MeshSet &meshes)
{
    m_scene = scene;
    if (meshes)
        m_meshes = meshes->empty() ? core::MeshSet() : meshes;
    clampSelection();
    if (meshes)
        emit sceneReplaced();
    emit changed();
}

void Document::clampSelection()
{
    const int objects = int(m_scene.objects.size());
    const int lights = int(m_scene.lights.size());
    if (m_selectedObject >= objects || (m_selectedObject < 0 && objects > 0))
        setSelectedObject(objects - 1);
    if (m_selectedLight >= lights || (m_selectedLight < 0 && lights > 0))
        setSelectedLight(lights - 1);
}

void Document::setSelectedObject(int index)
{
    index = std::clamp(index, -1, int(m_scene.objects.size()) - 1);
    if (index == m_selectedObject)
        return;
    m_selectedObject = index;
    emit selectedObjectChanged(index);
}

void Document::setSelectedLight(int index)
{
    index = std::clamp(index, -1, int(m_scene.lights.size()) - 1);
    if (index == m_selectedLight)
        return;
    m_selectedLight = index;
    emit selectedLightChanged(index);
}

bool Document::setMaterial(int index, const core::Material &material, const QString &mergeKey)
{
    if (!inRange(index, m_scene.objects.size()))
        return false;
    core::Scene after = m_scene;
    core::Object &o = after.objects[size_t(index)];
    if (o.material == material)
        return false;
    core::Material named = material;
    if (named.name == o.material.name) {
        // The values changed under a shared name: the object's own material from now on.
        core::Material valuesBefore = o.material;
        valuesBefore.name = named.name;
        if (!(valuesBefore == named))
            named.name = editedMaterialName(named.name);
    }
    o.material = named;
    o.materialRef.clear();
    return pushEdit(tr("Edit material of %1").arg(QString::fromStdString(o.name)),
                    mergeKey.isEmpty() ? QStringLiteral("material:%1").arg(index) : mergeKey, after);
}

void Document::setSharedMaterialName(std::function<bool(const std::string &)> isShared)
{
    m_isSharedName = std::move(isShared);
}

bool Document::isSharedMaterialName(const std::string &name) const
{
    return core::findLibraryMaterial(name).has_value() || (m_isSharedName && m_isSharedName(name));
}

std::string Document::editedMaterialName(const std::string &name) const
{
    return isSharedMaterialName(name) ? tr("%1 (edited)").arg(QString::fromStdString(name)).toStdString()
                                      : name;
}

bool Document::setLight(int index, const core::Light &light, const QString &mergeKey)
{
    if (!inRange(index, m_scene.lights.size()))
        return false;
    core::Scene after = m_scene;
    const core::Light &current = m_scene.lights[size_t(index)];
    after.lights[size_t(index)] = light;
    // A direction the user set (typed, or the arrow dragged) frees the spot from its lookAt.
    if (light.direction != current.direction && light.lookAt == current.lookAt)
        after.lights[size_t(index)].lookAt.reset();
    return pushEdit(tr("Edit light %1").arg(QString::fromStdString(light.name)),
                    mergeKey.isEmpty() ? QStringLiteral("light:%1").arg(index) : mergeKey, after);
}

int Document::addLight(core::LightType type)
{
    core::Light l = core::lightTypeInfo(type).defaults;  // the type's defaults (core/model/lighttypes)
    l.type = type;
    int sameType = 1, placed = 0;
    for (const core::Light &other : m_scene.lights) {
        sameType += other.type == type ? 1 : 0;
        placed += isPlaced(other.type) ? 1 : 0;
    }
    l.name = uniqueLightName(m_scene, typeName(type) + " " + std::to_string(sameType));
    // Placed where the user sees it, each new one elsewhere (ui/editing/lightplacement.h).
    l = placeNewLight(l, m_scene, objectMeshes(), placed, m_selectedObject);
    // A new spot keeps aiming at what it was aimed at: the selected object, else the point.
    if (core::usesField(type, core::kFieldDirection) && core::usesField(type, core::kFieldPosition)) {
        core::Light::LookAt look;
        if (inRange(m_selectedObject, m_scene.objects.size()) &&
            !m_scene.objects[size_t(m_selectedObject)].name.empty())
            look.object = m_scene.objects[size_t(m_selectedObject)].name;
        else
            look.point = core::placementSubject(m_scene, objectMeshes(), -1).centre;
        l.lookAt = look;
    }
    core::Scene after = m_scene;
    after.lights.push_back(l);
    if (!pushEdit(tr("Add %1 light").arg(QString::fromStdString(typeName(type))), {}, after))
        return -1;
    const int index = int(m_scene.lights.size()) - 1;
    setSelectedLight(index);
    return index;
}

bool Document::removeLight(int index)
{
    if (!inRange(index, m_scene.lights.size()))
        return false;
    const int selection = selectionAfterRemoval(m_selectedLight, index, int(m_scene.lights.size()));
    core::Scene after = m_scene;
    const QString name = QString::fromStdString(after.lights[size_t(index)].name);
    after.lights.erase(after.lights.begin() + index);
    if (!pushEdit(tr("Remove light %1").arg(name), {}, after))
        return false;
    setSelectedLight(selection);
    return true;
}

int Document::duplicateLight(int index)
{
    if (!inRange(index, m_scene.lights.size()))
        return -1;
    core::Scene after = m_scene;
    core::Light copy = after.lights[size_t(index)];
    copy.name = uniqueLightName(m_scene, copy.name + " copy");
    after.lights.insert(after.lights.begin() + index + 1, copy);
    if (!pushEdit(tr("Duplicate light %1").arg(QString::fromStdString(copy.name)), {}, after))
        return -1;
    setSelectedLight(index + 1);
    return index + 1;
}

bool Document::setLightEnabled(int index, bool enabled)
{
    if (!inRange(index, m_scene.lights.size()))
        return false;
    core::Light l = m_scene.lights[size_t(index)];
    l.enabled = enabled;
    core::Scene after = m_scene;
    after.lights[size_t(index)] = l;
    return pushEdit(enabled ? tr("Enable light") : tr("Disable light"), {}, after);
}

bool Document::renameLight(int index, const QString &name)
{
    if (!inRange(index, m_scene.lights.size()))
        return false;
    core::Scene after = m_scene;
    after.lights[size_t(index)].name = name.toStdString();
    return pushEdit(tr("Rename light to %1").arg(name), {}, after);
}

int Document::addObject(core::GeometryKind builtin)
{
    if (builtin == core::GeometryKind::File)
        return -1;
    core::Object o;
    int sameKind = 1;
    for (const core::Object &other : m_scene.objects)
        sameKind += other.geometry.kind == builtin ? 1 : 0;
    o.name = kindName(builtin) + " " + std::to_string(sameKind);
    o.geometry.kind = builtin;
    // Beside the others, on the floor if there is one (core/view/placement.h), not inside them.
    if (const std::optional<core::Box> box = core::objectWorldBox(o, nullptr))
        o.transform.translate += core::besideOthers(m_scene, objectMeshes(), *box);
    core::Scene after = m_scene;
    after.objects.push_back(o);
    // Keep the mesh list aligned with the objects when it is in use (File objects exist).
    SceneCommand::Meshes meshes;
    if (m_meshes) {
        auto grown = std::make_shared<core::MeshList>(*m_meshes);  // handles, not meshes
        grown->resize(after.objects.size());
        meshes = std::move(grown);
    }
    if (!pushEdit(tr("Add %1").arg(QString::fromStdString(kindName(builtin))), {}, after, meshes))
        return -1;
    const int index = int(m_scene.objects.size()) - 1;
    setSelectedObject(index);
    return index;
}

int Document::duplicateObject(int index)
{
    if (!inRange(index, m_scene.objects.size()))
        return -1;
    core::Object copy = m_scene.objects[size_t(index)];
    copy.name = uniqueName(m_scene.objects, copy.name + " copy");
    // The copy stands beside the others (core::besideOthers), so it is seen and can be picked.
    const core::Mesh *mesh = core::meshAt(objectMeshes(), size_t(index));
    if (const std::optional<core::Box> box = core::objectWorldBox(copy, mesh))
        copy.transform.translate += core::besideOthers(m_scene, objectMeshes(), *box);
    core::Scene after = m_scene;
    after.objects.insert(after.objects.begin() + index + 1, copy);
    SceneCommand::Meshes meshes;
    if (m_meshes) {
        auto grown = std::make_shared<core::MeshList>(*m_meshes);  // handles: the copy shares the mesh
        grown->resize(m_scene.objects.size());
        grown->insert(grown->begin() + index + 1, (*grown)[size_t(index)]);
        meshes = std::move(grown);
    }
    if (!pushEdit(tr("Duplicate %1").arg(QString::fromStdString(m_scene.objects[size_t(index)].name)), {},
                  after, meshes))
        return -1;
    setSelectedObject(index + 1);
    return index + 1;
}

bool Document::removeObject(int index)
{
    if (!inRange(index, m_scene.objects.size()))
        return false;
    const int selection = selectionAfterRemoval(m_selectedObject, index, int(m_scene.objects.size()));
    core::Scene after = m_scene;
    const QString name = QString::fromStdString(after.objects[size_t(index)].name);
    after.objects.erase(after.objects.begin() + index);
    SceneCommand::Meshes meshes;
    if (m_meshes) {
        auto shrunk = std::make_shared<core::MeshList>(*m_meshes);
        if (size_t(index) < shrunk->size())
            shrunk->erase(shrunk->begin() + index);
        meshes = std::move(shrunk);
    }
    if (!pushEdit(tr("Remove %1").arg(name), {}, after, meshes))
        return false;
    setSelectedObject(selection);
    return true;
}

bool Document::setObject(int index, const core::Object &object, const QString &mergeKey)
{
    if (!inRange(index, m_scene.objects.size()))
        return false;
    core::Object o = object;
    const core::Object &current = m_scene.objects[size_t(index)];
    if (o.geometry.kind == core::GeometryKind::File && !(o.geometry == current.geometry))
        return false;  // a different file would need a mesh the document does not have
    if (o.geometry.kind == core::GeometryKind::Sphere)
        o.geometry.segments = std::clamp(o.geometry.segments, kMinSegments, core::kMaxSphereSegments);
    if (!(o.material == current.material))
        o.materialRef.clear();
    core::Scene after = m_scene;
    after.objects[size_t(index)] = o;
    return pushEdit(tr("Edit %1").arg(QString::fromStdString(o.name)),
                    mergeKey.isEmpty() ? QStringLiteral("object:%1").arg(index) : mergeKey, after);
}

bool Document::setCamera(const core::Camera &camera, const QString &mergeKey)
{
    core::Scene after = m_scene;
    after.camera = camera;
    return pushEdit(tr("Move camera"), mergeKey.isEmpty() ? QStringLiteral("camera") : mergeKey, after);
}

bool Document::setBackground(const core::Color &background, const QString &mergeKey)
{
    core::Scene after = m_scene;
    after.background = background;
    return pushEdit(tr("Background colour"), mergeKey.isEmpty() ? QStringLiteral("background") : mergeKey,
                    after);
}

bool Document::setViews(const std::vector<core::SavedView> &views, const QString &label)
{
    core::Scene after = m_scene;
    after.views = views;
    return pushEdit(label, {}, after);
}

bool Document::setShading(const core::Shading &shading)
{
    core::Scene after = m_scene;
    after.shading = shading;
    return pushEdit(tr("Shading"), {}, after);
}

bool Document::setEncoding(core::Encoding encoding)
{
    core::Scene after = m_scene;
    after.encoding = encoding;
    return pushEdit(tr("Output encoding"), {}, after);
}

bool Document::setIllumination(const core::Illumination &illumination, const QString &mergeKey)
{
    core::Scene after = m_scene;
    after.illumination = illumination;
    return pushEdit(tr("Illumination"), mergeKey.isEmpty() ? QStringLiteral("illumination") : mergeKey,
                    after);
}

}  // namespace ui
