#include "ui/panels/texturemapslots.h"

#include "core/io/textureio.h"
#include "core/model/texturelookup.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QImage>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>

namespace ui {

namespace {

const char *const kSlotNames[2] = {"k_d map", "k_s map"};
const char *const kSlotKeys[2] = {"kdMap", "ksMap"};

core::TextureMap &slotMap(core::Material &m, int slot)
{
    return slot == TextureMapSlots::KdMap ? m.kdMap : m.ksMap;
}
const core::TextureMap &slotMap(const core::Material &m, int slot)
{
    return slot == TextureMapSlots::KdMap ? m.kdMap : m.ksMap;
}

/// The texture as a thumbnail of `side` pixels (its aspect kept), its texels as they are.
QPixmap thumbnailOf(const core::Texture &t, int side)
{
    const QImage image(t.rgb.data(), t.width, t.height, 3 * t.width, QImage::Format_RGB888);
    return QPixmap::fromImage(image.scaled(side, side, Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

}  // namespace

TextureMapSlots::TextureMapSlots(Document *document, QWidget *parent)
    : QGroupBox(tr("Texture maps"), parent), m_document(document)
{
    setObjectName(QStringLiteral("textureMaps"));
    setToolTip(tr("CONTRACT §6: k_d(p) = k_d ⊙ T(p) and k_s(p) = k_s ⊙ T(p); a map's image at the "
                  "surface's (u, v), bilinear, repeating"));
    auto *grid = new QGridLayout(this);
    for (int slot = 0; slot < 2; ++slot) {
        Row &r = m_rows[size_t(slot)];
        r.thumbnail = new QLabel(this);
        r.thumbnail->setFixedSize(kThumbnail, kThumbnail);
        r.thumbnail->setFrameShape(QFrame::StyledPanel);
        r.thumbnail->setAlignment(Qt::AlignCenter);
        r.file = new QLabel(this);
        r.file->setTextFormat(Qt::PlainText);
        r.load = new QPushButton(tr("Load…"), this);
        r.load->setObjectName(QStringLiteral("%1Load").arg(QLatin1String(kSlotKeys[slot])));
        r.load->setToolTip(tr("Load a PNG or JPEG as the %1").arg(QLatin1String(kSlotNames[slot])));
        r.clear = new QPushButton(tr("Clear"), this);
        r.clear->setObjectName(QStringLiteral("%1Clear").arg(QLatin1String(kSlotKeys[slot])));
        r.clear->setToolTip(tr("Remove the %1 (T = 1)").arg(QLatin1String(kSlotNames[slot])));
        grid->addWidget(new QLabel(QLatin1String(kSlotNames[slot]), this), 2 * slot, 0);
        grid->addWidget(r.file, 2 * slot, 1, 1, 3);
        grid->addWidget(r.thumbnail, 2 * slot + 1, 1);
        grid->addWidget(r.load, 2 * slot + 1, 2);
        grid->addWidget(r.clear, 2 * slot + 1, 3);
        connect(r.load, &QPushButton::clicked, this, [this, slot] { chooseFile(Slot(slot)); });
        connect(r.clear, &QPushButton::clicked, this, [this, slot] { clear(Slot(slot)); });
    }
    grid->setColumnStretch(1, 1);
    connect(m_document, &Document::changed, this, &TextureMapSlots::refresh);
    connect(m_document, &Document::selectedObjectChanged, this, &TextureMapSlots::refresh);
    refresh();
}

void TextureMapSlots::chooseFile(Slot slot)
{
    const QString folder = m_document->filePath().isEmpty() ? QString()
                                                            : QFileInfo(m_document->filePath()).absolutePath();
    const QString path = QFileDialog::getOpenFileName(this, tr("Load %1").arg(QLatin1String(kSlotNames[slot])),
                                                      folder, tr("Images (*.png *.jpg *.jpeg)"));
    if (!path.isEmpty())
        loadFile(slot, path);
}

bool TextureMapSlots::loadFile(Slot slot, const QString &path)
{
    const int index = m_document->selectedObject();
    const auto &objects = m_document->scene().objects;
    if (index < 0 || size_t(index) >= objects.size())
        return false;
    const core::Result<core::TextureHandle> read = core::readTextureFile(path.toStdString());
    if (!read) {
        showError(this, tr("Cannot load the %1").arg(QLatin1String(kSlotNames[slot])),
                  QString::fromStdString(read.error().message()));
        return false;
    }
    // Relative to the scene's folder when the image lies below it, so the pair can move.
    QString file = QFileInfo(path).absoluteFilePath();
    if (!m_document->filePath().isEmpty()) {
        const QString rel = QFileInfo(m_document->filePath()).absoluteDir().relativeFilePath(file);
        if (!rel.startsWith(QLatin1String("..")))
            file = rel;
    }
    core::Material m = objects[size_t(index)].material;
    slotMap(m, slot) = core::TextureMap(file.toStdString(), read.value());
    m_document->endInteraction();  // a step of its own
    const bool changed = m_document->setMaterial(index, m);
    m_document->endInteraction();
    return changed;
}

bool TextureMapSlots::clear(Slot slot)
{
    const int index = m_document->selectedObject();
    const auto &objects = m_document->scene().objects;
    if (index < 0 || size_t(index) >= objects.size())
        return false;
    core::Material m = objects[size_t(index)].material;
    if (slotMap(m, slot).empty())
        return false;
    slotMap(m, slot) = core::TextureMap();
    m_document->endInteraction();
    const bool changed = m_document->setMaterial(index, m);
    m_document->endInteraction();
    return changed;
}

void TextureMapSlots::refresh()
{
    const int index = m_document->selectedObject();
    const auto &objects = m_document->scene().objects;
    const bool has = index >= 0 && size_t(index) < objects.size();
    setEnabled(has);
    for (int slot = 0; slot < 2; ++slot) {
        Row &r = m_rows[size_t(slot)];
        core::TextureMap map;
        if (has)
            map = slotMap(objects[size_t(index)].material, slot);
        const core::TextureHandle t = has ? core::mapTexture(map, core::meshAt(m_document->objectMeshes(), size_t(index)))
                                          : nullptr;
        r.clear->setEnabled(!map.empty());
        if (map.empty()) {
            r.file->setText(tr("none (T = 1)"));
            r.file->setToolTip({});
        } else {
            const QString path = QString::fromStdString(map.path);
            r.file->setText(QFileInfo(path).fileName() +
                            (t ? QStringLiteral(" (%1×%2)").arg(t->width).arg(t->height) : tr(" (not loaded)")));
            r.file->setToolTip(errorLine(path));
        }
        // Every document change (each step of an α drag) lands here: the thumbnail is scaled
        // and redrawn only when its texture changes.
        if (r.drawn && t == r.shown)
            continue;
        r.shown = t;
        r.drawn = true;
        if (t)
            r.thumbnail->setPixmap(thumbnailOf(*t, kThumbnail));
        else
            r.thumbnail->clear();
    }
}

}  // namespace ui
