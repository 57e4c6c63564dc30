// The live 3D preview: QOpenGLWidget, OpenGL 3.3 core, instanced billboards in three layers.
#pragma once

#include <QColor>
#include <QImage>
#include <QOpenGLWidget>
#include <QPointF>
#include <QSurfaceFormat>
#include <QVector3D>
#include <memory>
#include <vector>

#include "pyrograph/core/vec3.h"

namespace pyro::app {

class SimulationController;
struct FrameSnapshot;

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
    // The image is QImage::Format_RGBA8888_Premultiplied (or another premultiplied format):
    // additive layers add colour (toned like the widget: linear while thin, saturating towards
    // their emitters' colour when thick); with transparentBackground they also write coverage
    // (max of their RGB), and ground, grid and bodies are left out so only the effect remains.
    QImage renderImage(const QSize& size, bool transparentBackground);

    // Added by the viewport owner -------------------------------------------------------
    // The OpenGL 3.3 core format this widget asks for (an application may make it the default).
    static QSurfaceFormat surfaceFormat();
    // Why this display cannot give the viewport its OpenGL 3.3 core context, or an empty string
    // when it can. Creates (and drops) a context on an offscreen surface; call it on the GUI
    // thread after the QApplication exists, before any ViewportWidget is shown: Qt 6.4 crashes
    // painting a window that holds a QOpenGLWidget when there is no OpenGL at all.
    static QString openGlProblem();

    // Draw this snapshot (tests, tools); the controller's next frame replaces it.
    void setSnapshot(std::shared_ptr<const FrameSnapshot> snapshot);
    std::shared_ptr<const FrameSnapshot> snapshot() const;

    DebugView debugView() const;
    bool showOverlay() const;
    void setShowGround(bool show);     // ground plane with grid (default on)
    // Guide lines over the fire (emitters' and forces' outlines, app/viewport/guides.h): x y z
    // r g b floats, two vertices a segment. Drawn in the widget only, never in renderImage's
    // images (flipbooks, thumbnails). Empty draws none.
    void setGuideLines(std::vector<float> lines);
    const std::vector<float>& guideLines() const;
    // The key light's guide (guides.h, addKeyLightGuide): a sun towards keyLightGuideDirection,
    // 0.3 × the camera's distance from its target, with an arrow the way the light
    // travels. Drawn while `show` is on (the editor turns it on with the Output node's guides)
    // and always during a key-light drag, in the widget only.
    void setShowKeyLightGuide(bool show);
    bool showKeyLightGuide() const;
    // The key light as its owner edits it (the editor: its active Output node's direction),
    // which may be ahead of the drawn frame's. The guide points along it and a drag starts from
    // it; until one is set, or when it is too short to be a direction, both use the drawn frame's.
    void setEditedKeyLight(pyro::Vec3 towardsLight);
    // The direction the key light's guide points: the drag's while one is under way, else the
    // edited or the drawn frame's key light (unit length).
    pyro::Vec3 keyLightGuideDirection() const;
    bool draggingKeyLight() const;  // between a Ctrl+left press and its release
    // Ends a key-light drag under way (keyLightDragFinished) as its release would: the editor
    // calls it when the drag's ground moves (an undo, a new graph). The widget ends one itself
    // when it loses the focus (a dialog opened mid-drag takes the focus and the release) and on
    // another press.
    void endKeyLightDrag();
    // The part of the view a flipbook cell shows (renderImage at a square size): the square of
    // the widget's height about its centre. With the frame shown the widget darkens what lies
    // outside it and outlines it (not in images).
    static QRectF flipbookFrame(const QSize& widget);
    void setShowFlipbookFrame(bool show);
    bool showFlipbookFrame() const;
    void setShowBodies(bool show);     // shaded spheres (default on)
    // Sprites as GL points whenever every sprite fits in the implementation's largest point (the
    // default; otherwise one triangle each, as with this off). Both draw the same picture.
    void setPointSprites(bool on);
    bool pointSprites() const;
    void setBackgroundColor(const QColor& color);

    // Camera: orbit around target (m) at distance (m); yaw about +y, pitch above the horizon.
    // Held within what the orbit and zoom reach (distance 0.02-5000 m, pitch ±89°); a value that
    // is not a number leaves the current one.
    void setCamera(const QVector3D& target, float distance, float yawDeg, float pitchDeg);
    QVector3D cameraTarget() const;
    float cameraDistance() const;
    float cameraYaw() const;    // degrees
    float cameraPitch() const;  // degrees
    // The camera's unit axes in the world: to the image's right, its up, and into the image.
    struct CameraAxes {
        QVector3D right, up, forward;
    };
    CameraAxes cameraAxes() const;
    // Pixel of a world point in an image of the given size rendered with the current camera;
    // (NaN, NaN) for a point nearer than the camera's near plane (or behind the eye), which the
    // viewport clips.
    QPointF project(const pyro::Vec3& world, const QSize& imageSize) const;

    // Preview resolution. The widget draws its scene at this fraction of its pixels along each
    // axis and scales the result up to them (bilinear) as it resolves the flame light. Drawing
    // the fire's soft sprites is bound by fill rate on a software rasteriser (docs/performance.md,
    // "Viewport"), and half resolution draws a quarter of their fragments. renderImage() always
    // renders at the size it is given. Setting a scale turns the automatic choice off.
    static constexpr double kMinRenderScale = 0.25;
    void setRenderScale(double scale);  // clamped to [kMinRenderScale, 1]; NaN counts as 1
    double renderScale() const;         // the scale the next frame is drawn at
    // Automatic preview resolution: after each painted frame the scale follows
    // nextAutoRenderScale() from the time the frame took (the larger of its CPU and GL times).
    void setAutoRenderScale(bool on);
    bool autoRenderScale() const;
    // The rule of the automatic scale, given the scale a frame was drawn at and the milliseconds
    // it took. Frames above kFrameBudgetMs step down one level of kRenderScaleLevels. A frame
    // steps up one level when, with its fragments grown by the area ratio, it would still take
    // less than 0.8 of the budget. A frame's fixed costs do not grow with the area, so that
    // estimate errs on the slow side and the scale does not swing between two levels.
    static constexpr double kFrameBudgetMs = 40.0;  // 25 frames a second
    static constexpr double kRenderScaleLevels[] = {1.0, 0.75, 0.5, 0.35, 0.25};
    static double nextAutoRenderScale(double scale, double frameMs);

    struct RenderStats {
        double gpuMs = 0.0;       // GL time of the last frame's draw (timer query), -1 if unknown
        double cpuMs = 0.0;       // GUI-thread time of the last paintGL, upload included
        double uploadMs = 0.0;    // part of cpuMs spent on instance buffer uploads
        double prepMs = 0.0;      // worker time of the last sort / preparation
        double fps = 0.0;         // frames painted per second (smoothed)
        QSize renderSize;         // pixels the last widget frame was drawn at (before scaling up)
        std::size_t drawnTracers = 0;
        std::size_t drawnSprites = 0;  // billboards: the drawn tracers' visible layers
        bool pointSprites = false;     // the last frame drew its sprites as points (setPointSprites)
        float maxPointSize = 0.0f;     // pixels: the largest point the GL draws (GL_POINT_SIZE_RANGE)
        int layers = 0;
        bool glOk = false;        // an OpenGL 3.3 core context was obtained
        QString glRenderer;
    };
    RenderStats stats() const;
    // True when every requested preparation has been uploaded (tools that need a settled frame).
    bool preparationIdle() const;
    // True while the worker is culling/sorting a frame.
    bool preparing() const;

Q_SIGNALS:
    void statsUpdated();
    // The camera moved: an orbit, pan or zoom, frameScene or setCamera.
    void cameraChanged();
    // Ctrl+left-drag turns the key light (guides.h, turnKeyLight): 0.4° a pixel, a drag to the
    // right turning it with the scene as an orbit does, a drag up raising it. Started on the press
    // (from keyLightGuideDirection), then the new unit direction towards the light on each
    // move, finished on the release. The viewport changes no scene itself: its owner sets the
    // Output node's Key light direction.
    void keyLightDragStarted();
    void keyLightDragged(QVector3D towardsLight);
    void keyLightDragFinished();

protected:
    void initializeGL() override;
    void resizeGL(int w, int h) override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void focusOutEvent(QFocusEvent* event) override;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace pyro::app
