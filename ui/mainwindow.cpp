#include "ui/mainwindow.h"

#include "core/io/sceneio.h"
#include "ui/document.h"
#include "ui/materialpanel.h"
#include "ui/objectmeshes.h"
#include "ui/viewport.h"

#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QImageWriter>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSaveFile>
#include <QStatusBar>

namespace ui {

MainWindow::MainWindow(QWidget *parent)
    : QMainWindow(parent),
      m_document(new Document(this)),
      m_viewport(new Viewport(m_document, this)),
      m_materialPanel(new MaterialPanel(m_document, this)),
      m_frameLabel(new QLabel(this)),
      m_rendererLabel(new QLabel(this))
{
    setWindowTitle(tr("Phong Editor"));
    setCentralWidget(m_viewport);

    auto *dock = new QDockWidget(tr("Material"), this);
    dock->setObjectName(QStringLiteral("materialDock"));
    dock->setWidget(m_materialPanel);
    addDockWidget(Qt::RightDockWidgetArea, dock);

    QMenu *file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&Open…"), QKeySequence::Open, this, &MainWindow::openSceneDialog);
    file->addAction(tr("&Export Image…"), QKeySequence(tr("Ctrl+E")), this, &MainWindow::exportImageDialog);
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);

    buildViewMenu();

    statusBar()->addWidget(m_frameLabel);
    statusBar()->addPermanentWidget(m_rendererLabel);
    connect(m_viewport, &Viewport::frameRendered, this,
            [this](double ms) { m_frameLabel->setText(tr("frame %1 ms").arg(ms, 0, 'f', 2)); });
    connect(m_viewport, &Viewport::glInitialized, this, [this](bool ok) {
        m_rendererLabel->setText(ok ? m_viewport->glRendererName() : tr("no OpenGL: %1").arg(m_viewport->glError()));
    });
    connect(m_document, &Document::sceneReplaced, this, [this] {
        const QString path = m_document->filePath();
        setWindowTitle(path.isEmpty() ? tr("Phong Editor") : tr("%1 — Phong Editor").arg(QFileInfo(path).fileName()));
    });
}

void MainWindow::buildViewMenu()
{
    QMenu *view = menuBar()->addMenu(tr("&View"));
    // Term views are a view setting (not saved); interpolation and reflection are scene data.
    auto *terms = new QActionGroup(this);
    const std::pair<QString, core::TermView> termItems[] = {
        {tr("&Combined"), core::TermView::Combined},
        {tr("&Ambient term"), core::TermView::Ambient},
        {tr("&Diffuse term"), core::TermView::Diffuse},
        {tr("&Specular term"), core::TermView::Specular}};
    for (const auto &[label, term] : termItems) {
        QAction *a = view->addAction(label);
        a->setCheckable(true);
        a->setChecked(term == m_viewport->termView());
        terms->addAction(a);
        connect(a, &QAction::triggered, this, [this, term = term] { m_viewport->setTermView(term); });
    }
    view->addSeparator();
    auto *interpolation = new QActionGroup(this);
    const std::pair<QString, core::Interpolation> interpItems[] = {
        {tr("&Flat"), core::Interpolation::Flat},
        {tr("&Gouraud"), core::Interpolation::Gouraud},
        {tr("&Phong interpolation"), core::Interpolation::Phong}};
    for (const auto &[label, mode] : interpItems) {
        QAction *a = view->addAction(label);
        a->setCheckable(true);
        interpolation->addAction(a);
        connect(a, &QAction::triggered, this, [this, mode = mode] {
            core::Shading s = m_document->scene().shading;
            s.interpolation = mode;
            m_document->setShading(s);
        });
        connect(m_document, &Document::changed, a,
                [this, a, mode = mode] { a->setChecked(m_document->scene().shading.interpolation == mode); });
        a->setChecked(m_document->scene().shading.interpolation == mode);
    }
    view->addSeparator();
    auto *reflection = new QActionGroup(this);
    const std::pair<QString, core::Reflection> reflItems[] = {
        {tr("Phong &reflection"), core::Reflection::Phong},
        {tr("&Blinn-Phong reflection"), core::Reflection::BlinnPhong}};
    for (const auto &[label, model] : reflItems) {
        QAction *a = view->addAction(label);
        a->setCheckable(true);
        reflection->addAction(a);
        connect(a, &QAction::triggered, this, [this, model = model] {
            core::Shading s = m_document->scene().shading;
            s.reflection = model;
            m_document->setShading(s);
        });
        connect(m_document, &Document::changed, a,
                [this, a, model = model] { a->setChecked(m_document->scene().shading.reflection == model); });
        a->setChecked(m_document->scene().shading.reflection == model);
    }
}

bool MainWindow::openScene(const QString &path, QString *error)
{
    const core::Result<core::Scene> scene = core::readSceneFile(path.toStdString());
    if (!scene) {
        if (error)
            *error = QString::fromStdString(scene.error().message());
        return false;
    }
    const core::Result<std::vector<core::Mesh>> meshes =
        loadObjectMeshes(scene.value(), QFileInfo(path).absolutePath().toStdString());
    if (!meshes) {
        if (error)
            *error = QString::fromStdString(meshes.error().message());
        return false;
    }
    m_document->setScene(scene.value(), path, meshes.value());
    return true;
}

bool MainWindow::writeImage(const core::Image &image, const QString &path, QString *error)
{
    const auto fail = [&](const QString &why) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(path, why);
        return false;
    };
    if (image.empty())
        return fail(QStringLiteral("empty image"));
    // The file is opaque, as phong-render's: CONTRACT §1 gives uncovered pixels the background
    // colour, and a viewer would show transparency instead if alpha (the coverage) were kept.
    std::vector<std::uint8_t> rgba8 = image.toRgba8();
    for (size_t k = 3; k < rgba8.size(); k += 4)
        rgba8[k] = 255;
    const QImage q(rgba8.data(), image.width, image.height, image.width * 4, QImage::Format_RGBA8888);
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return fail(file.errorString());
    QImageWriter writer(&file, QFileInfo(path).suffix().toLower().toLatin1());
    if (!writer.write(q.convertToFormat(QImage::Format_RGB888))) {
        file.cancelWriting();
        return fail(writer.errorString());
    }
    if (!file.commit())
        return fail(file.errorString());
    return true;
}

void MainWindow::openSceneDialog()
{
    const QString path = QFileDialog::getOpenFileName(this, tr("Open Scene"), {}, tr("Phong scenes (*.json);;All files (*)"));
    if (path.isEmpty())
        return;
    QString error;
    if (!openScene(path, &error))
        QMessageBox::warning(this, tr("Cannot open scene"), error);
}

void MainWindow::exportImageDialog()
{
    const QString path = QFileDialog::getSaveFileName(this, tr("Export Image"), QStringLiteral("render.png"),
                                                      tr("Images (*.png *.jpg *.jpeg)"));
    if (path.isEmpty())
        return;
    const qreal dpr = m_viewport->devicePixelRatioF();
    QString error;
    const core::Image image = m_viewport->renderToImage(int(m_viewport->width() * dpr),
                                                        int(m_viewport->height() * dpr), 1, &error);
    if (image.empty() || !writeImage(image, path, &error))
        QMessageBox::warning(this, tr("Cannot export image"), error);
}

} // namespace ui
