#pragma once
// The "Probe" dock: the numbers behind the viewport's probe arrows. One row per enabled light
// and a total row; columns ambient, diffuse, specular and their sum, each as linear RGB (before
// clamping), evaluated by core::shadeLight at the probe's point (see ui/widgets/probe.h).
#include <QWidget>

class QLabel;
class QTableWidget;

namespace ui {

class Document;
class Viewport;

class ProbePanel : public QWidget
{
    Q_OBJECT
public:
    ProbePanel(Document *document, Viewport *viewport, QWidget *parent = nullptr);

    /// The table (rows: lights then "total"; columns: light, ambient, diffuse, specular, sum).
    QTableWidget *table() const { return m_table; }

private:
    void refresh();

    Document *m_document;
    Viewport *m_viewport;
    QLabel *m_where;
    QTableWidget *m_table;
};

}  // namespace ui
