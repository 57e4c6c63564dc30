// The live 3D preview: QOpenGLWidget, OpenGL 3.3 core, instanced billboards in three layers.
#pragma once

#include <QImage>
#include <QOpenGLWidget>
#include <memory>

namespace pyro::app {

class SimulationController;

enum class DebugView { None, Vortons, VelocitySlice };

class ViewportWidget : public QOpenGLWidget {
    Q_OBJECT
public:
    explicit ViewportWidget(QWidget* parent = nullptr);
    ~ViewportWidget() override;

    void setController(SimulationController* controller);
    void setDebugView(DebugView view);
    void setShowOverlay(bool show);
    void frameScene();  // camera to fit the current particles

    // Renders the current frame into an image of the given size with alpha (flipbook,
    // thumbnails). Uses an offscreen framebuffer; the widget needs a valid context.
    QImage renderImage(const QSize& size, bool transparentBackground);
};

}  // namespace pyro::app
