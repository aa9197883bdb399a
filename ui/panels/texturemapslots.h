#pragma once
// The Material dock's "Texture maps" group (CONTRACT §6): one slot per map, kd map and ks map,
// each with a thumbnail of its image, the file's name, Load… and Clear. Each Load and each
// Clear is one undo step (Document::setMaterial); a file that cannot be read is one error line
// in a box and the material stays as it was. It follows Document::selectedObject() itself.
#include "core/model/texture.h"

#include <QGroupBox>

#include <array>

class QLabel;
class QPushButton;

namespace ui {

class Document;

class TextureMapSlots : public QGroupBox
{
    Q_OBJECT
public:
    explicit TextureMapSlots(Document *document, QWidget *parent = nullptr);
    enum Slot { KdMap = 0, KsMap = 1 };
    /// Load: reads the image at `path` (core::readTextureFile) and makes it the selected
    /// object's map (the path relative to the scene's folder when it lies below it); false, with
    /// the error shown and nothing changed, when it cannot be read.
    bool loadFile(Slot slot, const QString &path);
    /// Clear: the selected object's map removed (T = 1); false when it had none.
    bool clear(Slot slot);
    /// Thumbnail side in pixels.
    static constexpr int kThumbnail = 48;
    QLabel *thumbnail(Slot slot) const { return m_rows[size_t(slot)].thumbnail; }
    QLabel *fileLabel(Slot slot) const { return m_rows[size_t(slot)].file; }
    QPushButton *loadButton(Slot slot) const { return m_rows[size_t(slot)].load; }
    QPushButton *clearButton(Slot slot) const { return m_rows[size_t(slot)].clear; }

private:
    struct Row
    {
        QLabel *thumbnail = nullptr;
        QLabel *file = nullptr;
        QPushButton *load = nullptr;
        QPushButton *clear = nullptr;
        core::TextureHandle shown;  ///< the texture the thumbnail shows (none: empty)
        bool drawn = false;         ///< the thumbnail was set once
    };
    void refresh();
    void chooseFile(Slot slot);

    Document *m_document;
    std::array<Row, 2> m_rows;
};

}  // namespace ui
