#include "ui/panels/presetbrowser.h"

#include "core/cpu/cpurenderer.h"
#include "core/io/materiallibrary.h"
#include "core/io/mtl.h"
#include "core/io/presetio.h"
#include "core/io/sceneio.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"

#include <QAction>
#include <QBoxLayout>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QJsonDocument>
#include <QJsonObject>
#include <QPixmap>
#include <QPointer>
#include <QRegularExpression>
#include <QSet>
#include <QStandardPaths>
#include <QToolButton>
#include <QTreeWidget>
#include <QUndoStack>
#include <QVBoxLayout>

#include <cstring>

namespace ui {

namespace {

constexpr int kPresetIndexRole = Qt::UserRole;
constexpr int kThumbnailSize = 64;
const QString kMaterialSuffix = QStringLiteral(".material.json");
const QString kLightsSuffix = QStringLiteral(".lights.json");

// Every value, so two materials share a thumbnail only when they render the same.
QString materialKey(const core::Material &m)
{
    return QStringLiteral("%1,%2,%3|%4,%5,%6|%7,%8,%9|%10")
        .arg(m.ka.r, 0, 'g', 17)
        .arg(m.ka.g, 0, 'g', 17)
        .arg(m.ka.b, 0, 'g', 17)
        .arg(m.kd.r, 0, 'g', 17)
        .arg(m.kd.g, 0, 'g', 17)
        .arg(m.kd.b, 0, 'g', 17)
        .arg(m.ks.r, 0, 'g', 17)
        .arg(m.ks.g, 0, 'g', 17)
        .arg(m.ks.b, 0, 'g', 17)
        .arg(m.shininess, 0, 'g', 17);
}

QString groupTitle(core::MaterialGroup g)
{
    QString s =
        QString::fromLatin1(core::materialGroupName(g).data(), qsizetype(core::materialGroupName(g).size()));
    if (!s.isEmpty())
        s[0] = s[0].toUpper();
    return s;
}

// The "format" member of a JSON file, "" when the text is not a JSON object.
QString sniffFormat(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return {};
    const QJsonDocument doc = QJsonDocument::fromJson(f.read(qint64(core::kMaxPresetFileBytes) + 1));
    return doc.isObject() ? doc.object().value(QStringLiteral("format")).toString() : QString();
}

PresetBrowser::Preset makePreset(PresetBrowser::Kind kind, const QString &name, const QString &path,
                                 const core::Material &material, const std::vector<core::Light> &lights = {})
{
    PresetBrowser::Preset p;
    p.kind = kind;
    p.name = name;
    p.path = path;
    p.material = material;
    p.lights = lights;
    return p;
}

}  // namespace

PresetBrowser::PresetBrowser(Document *document, QWidget *parent) :
    QWidget(parent), m_document(document), m_tree(new QTreeWidget(this))
{
    m_pool.setMaxThreadCount(1);
    m_tree->setHeaderHidden(true);
    m_tree->setIconSize(QSize(kThumbnailSize / 2, kThumbnailSize / 2));
    m_tree->setSelectionMode(QAbstractItemView::ExtendedSelection);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    buildActions();
    layout->addWidget(m_tree);
    connect(m_tree, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem *item) {
        const QVariant v = item->data(0, kPresetIndexRole);
        if (v.isValid())
            apply(m_presets[size_t(v.toInt())]);
    });
    connect(this, &PresetBrowser::thumbnailReady, this, &PresetBrowser::rebuildTree);
    // A user preset's name is shared like a library name: editing its values makes it "NAME (edited)".
    m_document->setSharedMaterialName([self = QPointer<PresetBrowser>(this)](const std::string &name) {
        return self && self->findUserMaterial(name).has_value();
    });
    reload();
}

PresetBrowser::~PresetBrowser()
{
    m_pool.clear();
    m_pool.waitForDone();
}

QString PresetBrowser::presetDirectory()
{
    const QString dir =
        QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/presets");
    QDir().mkpath(dir);
    return dir;
}

QString PresetBrowser::presetPath(Kind kind, const QString &name)
{
    QString base = name;
    static const QRegularExpression bad(QStringLiteral("[^A-Za-z0-9 _.\\-]"));
    base.replace(bad, QStringLiteral("_"));
    if (base.startsWith(QLatin1Char('.')))
        base[0] = QLatin1Char('_');  // no hidden files
    return presetDirectory() + QLatin1Char('/') + base +
           (kind == Kind::UserLights ? kLightsSuffix : kMaterialSuffix);
}

void PresetBrowser::reload()
{
    m_presets.clear();
    m_skipped.clear();
    for (const core::LibraryMaterial &lm : core::materialLibrary())
        m_presets.push_back(
            makePreset(Kind::Library, QString::fromStdString(lm.material.name), {}, lm.material));
    const QDir dir(presetDirectory());
    const QFileInfoList files =
        dir.entryInfoList({QStringLiteral("*.json")}, QDir::Files, QDir::Name | QDir::IgnoreCase);
    std::vector<Preset> rigs;
    for (const QFileInfo &info : files) {
        const QString path = info.absoluteFilePath();
        if (path.endsWith(kMaterialSuffix)) {
            auto m = core::readMaterialPresetFile(path.toStdString());
            if (!m) {
                m_skipped << messageOf(m.error());
                continue;
            }
            m_presets.push_back(
                makePreset(Kind::UserMaterial, QString::fromStdString(m.value().name), path, m.value()));
        } else if (path.endsWith(kLightsSuffix)) {
            auto l = core::readLightRigPresetFile(path.toStdString());
            if (!l) {
                m_skipped << messageOf(l.error());
                continue;
            }
            const QString name = info.fileName().chopped(kLightsSuffix.size());
            rigs.push_back(makePreset(Kind::UserLights, name, path, core::Material {}, l.value()));
        }
    }
    for (Preset &p : rigs)
        m_presets.push_back(std::move(p));
    for (const auto &[file, materials] : m_modelMaterials)
        for (const core::Material &m : materials)
            m_presets.push_back(makePreset(Kind::ModelMaterial, QString::fromStdString(m.name), file, m));
    rebuildTree();
    emit presetsChanged();
}

void PresetBrowser::rebuildTree()
{
    // Keep what the user had selected and expanded across rebuilds.
    QSet<QString> selected;
    for (QTreeWidgetItem *item : m_tree->selectedItems())
        selected.insert(item->text(0) + QLatin1Char('|') +
                        (item->parent() ? item->parent()->text(0) : QString()));
    QSet<QString> collapsed;
    for (int i = 0; i < m_tree->topLevelItemCount(); ++i)
        if (!m_tree->topLevelItem(i)->isExpanded())
            collapsed.insert(m_tree->topLevelItem(i)->text(0));
    m_tree->clear();
    QHash<QString, QTreeWidgetItem *> groups;
    const auto group = [&](const QString &title) {
        QTreeWidgetItem *&g = groups[title];
        if (!g) {
            g = new QTreeWidgetItem(m_tree, {title});
            g->setFlags(Qt::ItemIsEnabled);
        }
        return g;
    };
    // Fixed group order, even when a group is empty.
    for (core::MaterialGroup g : {core::MaterialGroup::Metals, core::MaterialGroup::Gems,
                                  core::MaterialGroup::Plastics, core::MaterialGroup::Rubbers})
        group(groupTitle(g));
    group(tr("My materials"));
    group(tr("My light rigs"));
    const std::vector<core::LibraryMaterial> &library = core::materialLibrary();
    for (size_t i = 0; i < m_presets.size(); ++i) {
        const Preset &p = m_presets[i];
        QString title;
        switch (p.kind) {
        case Kind::Library:
            title = groupTitle(library[i].group);
            break;
        case Kind::UserMaterial:
            title = tr("My materials");
            break;
        case Kind::UserLights:
            title = tr("My light rigs");
            break;
        case Kind::ModelMaterial:
            title = tr("From %1").arg(p.path);
            break;
        }
        QTreeWidgetItem *parent = group(title);
        auto *item = new QTreeWidgetItem(parent, {p.name});
        item->setData(0, kPresetIndexRole, int(i));
        if (p.kind != Kind::UserLights) {
            const QImage thumb = thumbnail(p.material);
            if (!thumb.isNull())
                item->setIcon(0, QIcon(QPixmap::fromImage(thumb)));
            item->setToolTip(0, QStringLiteral("ka %1 %2 %3\nkd %4 %5 %6\nks %7 %8 %9\nshininess %10")
                                    .arg(p.material.ka.r)
                                    .arg(p.material.ka.g)
                                    .arg(p.material.ka.b)
                                    .arg(p.material.kd.r)
                                    .arg(p.material.kd.g)
                                    .arg(p.material.kd.b)
                                    .arg(p.material.ks.r)
                                    .arg(p.material.ks.g)
                                    .arg(p.material.ks.b)
                                    .arg(p.material.shininess));
        } else {
            item->setToolTip(0, tr("%n light(s)", nullptr, int(p.lights.size())));
        }
        if (selected.contains(p.name + QLatin1Char('|') + title))
            item->setSelected(true);
    }
    for (QTreeWidgetItem *g : std::as_const(groups))
        g->setExpanded(!collapsed.contains(g->text(0)));
}

const PresetBrowser::Preset *PresetBrowser::find(Kind kind, const QString &name) const
{
    for (const Preset &p : m_presets)
        if (p.kind == kind && p.name == name)
            return &p;
    return nullptr;
}

std::optional<core::Material> PresetBrowser::findUserMaterial(const std::string &name) const
{
    if (const Preset *p = find(Kind::UserMaterial, QString::fromStdString(name)))
        return p->material;
    return std::nullopt;
}

bool PresetBrowser::apply(const Preset &preset)
{
    const QString key = QStringLiteral("preset:%1").arg(++m_applyCount);
    if (preset.kind != Kind::UserLights)
        return m_document->setMaterial(m_document->selectedObject(), preset.material, key);
    const std::vector<core::Light> &rig = preset.lights;
    if (m_document->scene().lights == rig)
        return false;
    // One undo step however many lights change: the edits go into one macro.
    QUndoStack *stack = m_document->undoStack();
    stack->beginMacro(tr("Apply light rig %1").arg(preset.name));
    for (size_t i = 0; i < rig.size(); ++i) {
        if (i >= m_document->scene().lights.size())
            m_document->addLight(rig[i].type);
        m_document->setLight(int(i), rig[i], QStringLiteral("%1:%2").arg(key).arg(i));
    }
    while (m_document->scene().lights.size() > rig.size())
        m_document->removeLight(int(m_document->scene().lights.size()) - 1);
    stack->endMacro();
    return true;
}

bool PresetBrowser::applyLibraryMaterial(const QString &name)
{
    const Preset *p = find(Kind::Library, name);
    return p && apply(*p);
}

Outcome<> PresetBrowser::saveCurrentMaterial(const QString &name)
{
    const int index = m_document->selectedObject();
    if (index < 0 || size_t(index) >= m_document->scene().objects.size())
        return Failure {tr("no object is selected")};
    if (name.trimmed().isEmpty())
        return Failure {tr("a preset needs a name")};
    core::Material m = m_document->scene().objects[size_t(index)].material;
    m.name = name.trimmed().toStdString();
    // CONTRACT §6: a preset lives apart from the scene, so its maps are saved absolute.
    for (core::TextureMap *map : {&m.kdMap, &m.ksMap})
        if (!map->empty() && map->path[0] != '*')
            map->path = QFileInfo(QString::fromStdString(
                                      core::resolveScenePath(m_document->filePath().toStdString(), map->path)))
                            .absoluteFilePath()
                            .toStdString();
    const auto saved =
        core::saveMaterialPresetFile(m, presetPath(Kind::UserMaterial, name.trimmed()).toStdString());
    if (!saved)
        return saved.error();
    reload();
    return {};
}

Outcome<> PresetBrowser::saveCurrentLights(const QString &name)
{
    if (name.trimmed().isEmpty())
        return Failure {tr("a preset needs a name")};
    const auto saved = core::saveLightRigPresetFile(
        m_document->scene().lights, presetPath(Kind::UserLights, name.trimmed()).toStdString());
    if (!saved)
        return saved.error();
    reload();
    return {};
}

Outcome<> PresetBrowser::renamePreset(Kind kind, const QString &name, const QString &newName)
{
    const auto fail = [](const QString &why) { return Outcome<>(Failure {why}); };
    const Preset *p = find(kind, name);
    if (!p || p->path.isEmpty() || (kind != Kind::UserMaterial && kind != Kind::UserLights))
        return fail(tr("%1: no such preset of yours").arg(name));
    const QString to = newName.trimmed();
    if (to.isEmpty())
        return fail(tr("a preset needs a name"));
    const QString newPath = presetPath(kind, to);
    if (to != name && (find(kind, to) || (QFileInfo::exists(newPath) && newPath != p->path)))
        return fail(tr("%1: a preset of that name exists").arg(to));
    const QString oldPath = p->path;
    if (kind == Kind::UserMaterial) {
        core::Material m = p->material;
        m.name = to.toStdString();
        const auto saved = core::saveMaterialPresetFile(m, newPath.toStdString());
        if (!saved)
            return saved.error();
    } else if (newPath != oldPath) {
        const auto saved = core::saveLightRigPresetFile(p->lights, newPath.toStdString());
        if (!saved)
            return saved.error();
    }
    // The new file is complete before the old one goes: a failure never loses the preset.
    if (newPath != oldPath)
        QFile::remove(oldPath);
    reload();
    return {};
}

Outcome<> PresetBrowser::deletePreset(Kind kind, const QString &name)
{
    const Preset *p = find(kind, name);
    if (!p || p->path.isEmpty() || (kind != Kind::UserMaterial && kind != Kind::UserLights))
        return Failure {tr("%1: no such preset of yours").arg(name)};
    QFile file(p->path);
    if (!file.remove())
        return Failure {QStringLiteral("%1: %2").arg(p->path, file.errorString())};
    reload();
    return {};
}

QString PresetBrowser::uniqueName(Kind kind, const QString &base) const
{
    QString name = base.trimmed().isEmpty() ? tr("preset") : base.trimmed();
    for (int n = 2; find(kind, name) || QFileInfo::exists(presetPath(kind, name)); ++n)
        name = QStringLiteral("%1 %2").arg(base.trimmed()).arg(n);
    return name;
}

Outcome<QString> PresetBrowser::importPresetFile(const QString &path)
{
    const std::string file = path.toStdString();
    const bool lights = sniffFormat(path) == QLatin1String("phong-lights");
    QString name;
    if (!lights) {
        auto m = core::readMaterialPresetFile(file);
        if (!m)
            return m.error();
        core::Material material = m.value();
        name = uniqueName(Kind::UserMaterial, QString::fromStdString(material.name));
        material.name = name.toStdString();
        const auto saved =
            core::saveMaterialPresetFile(material, presetPath(Kind::UserMaterial, name).toStdString());
        if (!saved)
            return saved.error();
    } else {
        auto l = core::readLightRigPresetFile(file);
        if (!l)
            return l.error();
        QString base = QFileInfo(path).fileName();
        for (const QString &suffix : {kLightsSuffix, QStringLiteral(".json")})
            if (base.endsWith(suffix))
                base.chop(suffix.size());
        name = uniqueName(Kind::UserLights, base);
        const auto saved =
            core::saveLightRigPresetFile(l.value(), presetPath(Kind::UserLights, name).toStdString());
        if (!saved)
            return saved.error();
    }
    reload();
    return name;
}

Outcome<> PresetBrowser::exportPreset(Kind kind, const QString &name, const QString &path)
{
    const Preset *p = find(kind, name);
    if (!p)
        return Failure {tr("%1: no such preset").arg(name)};
    const auto saved = kind == Kind::UserLights
                           ? core::saveLightRigPresetFile(p->lights, path.toStdString())
                           : core::saveMaterialPresetFile(p->material, path.toStdString());
    if (!saved)
        return saved.error();
    return {};
}

Outcome<int> PresetBrowser::importMtl(const QString &path)
{
    auto materials = core::readMtl(path.toStdString());
    if (!materials)
        return materials.error();
    if (materials.value().empty())
        return Failure {tr("%1: no materials (no newmtl line)").arg(path)};
    int n = 0;
    for (core::Material m : materials.value()) {
        const QString name = uniqueName(Kind::UserMaterial, QString::fromStdString(m.name));
        m.name = name.toStdString();
        const auto saved =
            core::saveMaterialPresetFile(m, presetPath(Kind::UserMaterial, name).toStdString());
        if (!saved) {
            reload();
            return saved.error();
        }
        ++n;
        // Seen by uniqueName for the next material of the same name.
        m_presets.push_back(makePreset(Kind::UserMaterial, name, presetPath(Kind::UserMaterial, name), m));
    }
    reload();
    return n;
}

Outcome<> PresetBrowser::exportMtl(const std::vector<core::Material> &materials, const QString &path)
{
    const auto saved = core::saveMtl(materials, path.toStdString());
    if (!saved)
        return saved.error();
    return {};
}

void PresetBrowser::addModelMaterials(const QString &modelFile, const std::vector<core::Material> &materials)
{
    if (materials.empty())
        return;
    // The newest model first replaces an earlier load of the same file.
    std::erase_if(m_modelMaterials, [&](const auto &entry) { return entry.first == modelFile; });
    m_modelMaterials.emplace_back(modelFile, materials);
    reload();
}

QImage PresetBrowser::renderThumbnail(const core::Material &material, int size)
{
    core::Scene scene = core::ballScene();  // its lights: the key from the upper right front
    core::Object sphere;
    sphere.name = "thumbnail";
    sphere.geometry.kind = core::GeometryKind::Sphere;
    sphere.geometry.segments = 32;
    sphere.material = material;
    scene.objects = {sphere};
    scene.camera = core::Camera {};
    scene.camera.eye = {0.0, 0.0, 3.0};
    core::CpuRenderOptions options;
    options.width = size;
    options.height = size;
    options.samples = 4;
    options.threads = 1;
    const core::Image image = core::renderCpu(scene, options);
    const std::vector<std::uint8_t> rgba8 = image.toRgba8();
    QImage q(size, size, QImage::Format_RGBA8888);
    for (int y = 0; y < size; ++y)
        std::memcpy(q.scanLine(y), rgba8.data() + size_t(y) * size_t(size) * 4, size_t(size) * 4);
    return q;
}

QImage PresetBrowser::thumbnail(const core::Material &material)
{
    const QString key = materialKey(material);
    const auto it = m_thumbnails.constFind(key);
    if (it != m_thumbnails.constEnd())
        return *it;
    if (!m_pending.contains(key)) {
        m_pending.insert(key, true);
        m_pool.start([this, key, material] {
            const QImage image = renderThumbnail(material, kThumbnailSize);
            // Queued to the GUI thread; dropped if the browser is gone (the destructor waits
            // for this task, and posted events die with their receiver).
            QMetaObject::invokeMethod(
                this,
                [this, key, image] {
                    m_pending.remove(key);
                    m_thumbnails.insert(key, image);
                    if (m_pending.isEmpty())
                        emit thumbnailReady();  // one rebuild for a batch
                },
                Qt::QueuedConnection);
        });
    }
    return {};
}

const PresetBrowser::Preset *PresetBrowser::selectedPreset() const
{
    for (QTreeWidgetItem *item : m_tree->selectedItems()) {
        const QVariant v = item->data(0, kPresetIndexRole);
        if (v.isValid())
            return &m_presets[size_t(v.toInt())];
    }
    return nullptr;
}

void PresetBrowser::buildActions()
{
    // Buttons in two columns that take the dock's width, so that none hides behind a toolbar's
    // overflow in a narrow dock (MTL import and export are frequent).
    const struct
    {
        QString text;
        void (PresetBrowser::*slot)();
    } actions[] = {
        {tr("Apply"), &PresetBrowser::askApply},
        {tr("Rename…"), &PresetBrowser::askRename},
        {tr("Save Material…"), &PresetBrowser::askSaveMaterial},
        {tr("Save Lights…"), &PresetBrowser::askSaveLights},
        {tr("Import…"), &PresetBrowser::askImport},
        {tr("Export…"), &PresetBrowser::askExport},
        {tr("Import MTL…"), &PresetBrowser::askImportMtl},
        {tr("Export MTL…"), &PresetBrowser::askExportMtl},
        {tr("Delete"), &PresetBrowser::askDelete},
    };
    auto *grid = new QGridLayout;
    grid->setSpacing(2);
    int k = 0;
    for (const auto &a : actions) {
        auto *action = new QAction(a.text, this);
        connect(action, &QAction::triggered, this, a.slot);
        auto *button = new QToolButton(this);
        button->setDefaultAction(action);
        button->setToolButtonStyle(Qt::ToolButtonTextOnly);
        button->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
        grid->addWidget(button, k / 2, k % 2);
        ++k;
    }
    static_cast<QBoxLayout *>(layout())->addLayout(grid);
}

void PresetBrowser::askApply()
{
    if (const Preset *p = selectedPreset())
        apply(*p);
}

void PresetBrowser::askSaveMaterial()
{
    const int index = m_document->selectedObject();
    const QString suggestion =
        index >= 0 && size_t(index) < m_document->scene().objects.size()
            ? QString::fromStdString(m_document->scene().objects[size_t(index)].material.name)
            : QString();
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Save Material Preset"), tr("Name:"),
                                               QLineEdit::Normal, suggestion, &ok);
    if (!ok)
        return;
    if (find(Kind::UserMaterial, name.trimmed()) &&
        showDialog(this, {QMessageBox::Question,
                          tr("Save Material Preset"),
                          tr("Replace the preset “%1”?").arg(name.trimmed()),
                          QMessageBox::Yes | QMessageBox::No,
                          QMessageBox::No,
                          {}})
                .button != QMessageBox::Yes)
        return;
    if (const auto saved = saveCurrentMaterial(name); !saved)
        showError(this, tr("Cannot save preset"), saved.error());
}

void PresetBrowser::askSaveLights()
{
    bool ok = false;
    const QString name =
        QInputDialog::getText(this, tr("Save Light Rig Preset"), tr("Name:"), QLineEdit::Normal, {}, &ok);
    if (!ok)
        return;
    if (find(Kind::UserLights, name.trimmed()) &&
        showDialog(this, {QMessageBox::Question,
                          tr("Save Light Rig Preset"),
                          tr("Replace the preset “%1”?").arg(name.trimmed()),
                          QMessageBox::Yes | QMessageBox::No,
                          QMessageBox::No,
                          {}})
                .button != QMessageBox::Yes)
        return;
    if (const auto saved = saveCurrentLights(name); !saved)
        showError(this, tr("Cannot save preset"), saved.error());
}

void PresetBrowser::askRename()
{
    const Preset *p = selectedPreset();
    if (!p || (p->kind != Kind::UserMaterial && p->kind != Kind::UserLights))
        return;
    const Kind kind = p->kind;
    const QString old = p->name;
    bool ok = false;
    const QString name =
        QInputDialog::getText(this, tr("Rename Preset"), tr("New name:"), QLineEdit::Normal, old, &ok);
    if (!ok || name == old)
        return;
    if (const auto renamed = renamePreset(kind, old, name); !renamed)
        showError(this, tr("Cannot rename preset"), renamed.error());
}

void PresetBrowser::askDelete()
{
    const Preset *p = selectedPreset();
    if (!p || (p->kind != Kind::UserMaterial && p->kind != Kind::UserLights))
        return;
    const Kind kind = p->kind;
    const QString name = p->name;
    if (showDialog(this, {QMessageBox::Question,
                          tr("Delete Preset"),
                          tr("Delete the preset “%1”?").arg(name),
                          QMessageBox::Yes | QMessageBox::No,
                          QMessageBox::No,
                          {}})
            .button != QMessageBox::Yes)
        return;
    if (const auto deleted = deletePreset(kind, name); !deleted)
        showError(this, tr("Cannot delete preset"), deleted.error());
}

void PresetBrowser::askImport()
{
    const QStringList paths =
        QFileDialog::getOpenFileNames(this, tr("Import Presets"), {}, tr("Phong presets (*.json)"));
    for (const QString &path : paths) {
        if (const auto imported = importPresetFile(path); !imported)
            showError(this, tr("Cannot import preset"), imported.error());
    }
}

void PresetBrowser::askExport()
{
    const Preset *p = selectedPreset();
    if (!p)
        return;
    const Kind kind = p->kind;
    const QString name = p->name;
    const QString suggestion =
        QFileInfo(presetPath(kind == Kind::UserLights ? Kind::UserLights : Kind::UserMaterial, name))
            .fileName();
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export Preset"), suggestion, tr("Phong presets (*.json)"));
    if (path.isEmpty())
        return;
    if (const auto exported = exportPreset(kind, name, path); !exported)
        showError(this, tr("Cannot export preset"), exported.error());
}

void PresetBrowser::askImportMtl()
{
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Import MTL"), {}, tr("Wavefront MTL (*.mtl)"));
    if (path.isEmpty())
        return;
    if (const auto imported = importMtl(path); !imported)
        showError(this, tr("Cannot import MTL"), imported.error());
}

Outcome<QString> PresetBrowser::exportSelectedObjectMtl(const QString &path)
{
    // The selected object's material: what the Material panel shows, never a library row
    // left selected somewhere in the list.
    const int index = m_document->selectedObject();
    const auto &objects = m_document->scene().objects;
    if (index < 0 || size_t(index) >= objects.size())
        return Failure {tr("Select an object first: Export MTL writes the selected object's material")};
    const core::Object &object = objects[size_t(index)];
    if (const auto exported = exportMtl({object.material}, path); !exported)
        return Failure {exported.error()};
    return tr("Wrote material \"%1\" of %2 to %3")
        .arg(QString::fromStdString(object.material.name), QString::fromStdString(object.name),
             QDir::toNativeSeparators(path));
}

QString PresetBrowser::suggestedMtlPath() const
{
    const int index = m_document->selectedObject();
    const auto &objects = m_document->scene().objects;
    QString base = index >= 0 && size_t(index) < objects.size()
                       ? QString::fromStdString(objects[size_t(index)].material.name)
                       : QStringLiteral("material");
    static const QRegularExpression unsafe(QStringLiteral("[^A-Za-z0-9 _.()-]"));
    base.replace(unsafe, QStringLiteral("_"));
    const QString folder = m_document->filePath().isEmpty() ? QDir::homePath()
                                                            : QFileInfo(m_document->filePath()).absolutePath();
    return QDir(folder).filePath((base.trimmed().isEmpty() ? QStringLiteral("material") : base.trimmed()) +
                                 QStringLiteral(".mtl"));
}

void PresetBrowser::askExportMtl()
{
    if (m_document->selectedObject() < 0) {
        showError(this, tr("Cannot export MTL"), tr("Select an object first"));
        return;
    }
    const QString path = QFileDialog::getSaveFileName(this, tr("Export MTL of the selected object's material"),
                                                      suggestedMtlPath(), tr("Wavefront MTL (*.mtl)"));
    if (path.isEmpty())
        return;
    const Outcome<QString> said = exportSelectedObjectMtl(path);
    if (!said)
        showError(this, tr("Cannot export MTL"), said.error());
    else
        emit statusMessage(said.value());
}

}  // namespace ui
