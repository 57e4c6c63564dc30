// ViewportWidget: OpenGL 3.3 core drawing of a PreparedFrame.
//
// Every frame is drawn into an offscreen target (scene, floating-point flame light and flame
// weight; see shaders.cpp) and resolved into the destination framebuffer with the flame's tone.
// Below full preview resolution only the particles are drawn small: the ground and the bodies
// go into a target of the output's size, and the resolve lays the particles' scaled-up layer
// over them (as games draw particles off screen at low resolution), so lines and silhouettes
// stay sharp.
//
// Threads: the simulation thread publishes snapshots; the FramePreparer thread culls and sorts
// them for the current view; the GUI thread only uploads the prepared instance array (one
// glBufferData orphan + glBufferSubData per new frame) and issues a handful of draw calls.
#include "viewport_widget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLShaderProgram>
#include <QPainter>
#include <QPainterPath>
#include <QPointer>
#include <QVector2D>
#include <QWheelEvent>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <vector>

#include "frame_prep.h"
#include "guides.h"
#include "orbit_camera.h"
#include "shaders.h"
#include "simulation_controller.h"

namespace pyro::app {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The fire light's flicker and wander, a function of simulated time so renders are repeatable.
float flicker(double t) {
    const double twoPi = 6.283185307179586;
    const double n = 0.5 * std::sin(twoPi * 1.7 * t) + 0.3 * std::sin(twoPi * 4.3 * t + 1.3) +
                     0.2 * std::sin(twoPi * 9.1 * t + 0.4);
    return float(0.8 + 0.2 * n);
}

pyro::Vec3 wander(double t) {
    const double twoPi = 6.283185307179586;
    return {float(std::sin(twoPi * 2.3 * t)), float(std::sin(twoPi * 3.1 * t + 1.0)),
            float(std::sin(twoPi * 1.9 * t + 2.0))};
}

// Flame tone (see kResolveFragment): light adds linearly up to this optical weight (two
// overlapping sprites of gain 0.35 are still exactly twice one)...
constexpr float kFlameKnee = 0.75f;
// ...and above it bends over towards this ceiling: a thick flame shows its emitters' colour
// at about full strength instead of summing to white.
constexpr float kFlameCeiling = 1.1f;

// The offscreen target of one destination size: scene (RGBA8), flame light (RGBA16F) and flame
// weight (R16F) textures and a depth-stencil buffer. The opaque target of a reduced preview has
// the scene texture only (colors 1).
struct HdrTarget {
    QSize size;
    int colors = 0;
    GLuint fbo = 0, depth = 0;
    GLuint color[3] = {0, 0, 0};
};

struct LightParams {
    QVector3D position;
    QVector3D color{1.0f, 0.55f, 0.22f};  // orange
    float intensity = 0.0f;
    float range = 0.5f;  // m
};

}  // namespace

struct ViewportWidget::Impl : public QOpenGLFunctions_3_3_Core {
    ViewportWidget* q = nullptr;
    QPointer<SimulationController> controller;
    std::shared_ptr<const FrameSnapshot> snapshot;
    std::shared_ptr<const PreparedFrame> uploaded;  // what the instance buffer holds
    std::unique_ptr<FramePreparer> preparer;
    ViewKey requestedView;
    bool requestPending = false;
    OrbitCamera camera;
    DebugView debug = DebugView::None;
    bool overlay = true, ground = true, bodies = true;
    QColor background{15, 16, 21};
    double renderScale = 1.0;  // the widget's preview resolution (setRenderScale)
    bool autoScale = false;

    // GL
    bool glReady = false, glFailed = false;
    QString glError;
    std::unique_ptr<QOpenGLShaderProgram> particleProg, particlePointProg, sphereProg, groundProg, lineProg, pointProg, resolveProg;
    GLuint resolveVao = 0;
    HdrTarget widgetTarget, imageTarget;  // paintGL's and renderImage's
    HdrTarget opaqueTarget;               // the ground and bodies at the output's size, below full preview resolution
    GLuint quadVbo = 0, spriteVbo = 0, particleVao = 0, particlePointVao = 0, instanceVbo = 0;
    bool pointSprites = true;     // setPointSprites
    GLint maxViewport[2] = {0, 0};  // GL_MAX_VIEWPORT_DIMS
    std::size_t instanceCapacity = 0;  // bytes
    GLuint sphereVao = 0, sphereVbo = 0, sphereIbo = 0, sphereInstVbo = 0;
    GLsizei sphereIndexCount = 0;
    GLuint groundVao = 0;
    GLuint lineVao = 0, lineVbo = 0;
    GLsizei lineVertexCount = 0;
    // Guides (setGuideLines): x y z r g b per vertex, uploaded when changed; drawn only by paintGL.
    std::vector<float> guides;
    bool guidesDirty = false, paintingWidget = false;
    GLuint guideVao = 0, guideVbo = 0;
    GLsizei guideVertexCount = 0;
    bool flipbookFrame = false;          // setShowFlipbookFrame
    bool keyLightGuide = false;          // setShowKeyLightGuide
    bool lightGuideUploaded = false;     // the guide buffer holds the key light's guide
    bool draggingLight = false;          // a Ctrl+left drag is turning the key light
    pyro::Vec3 dragLight;                // its direction, unit
    pyro::Vec3 editedLight;              // setEditedKeyLight; zero: none
    GLuint pointVao = 0, pointVbo = 0;
    GLsizei pointCount = 0;
    GLuint timerQuery[2] = {0, 0};
    int timerIndex = 0;
    bool timerIssued[2] = {false, false};
    double timerScale[2] = {1.0, 1.0};  // the preview scale each query's frame was drawn at
    double gpuMsScale = 1.0;            // the scale of the frame stats.gpuMs timed

    RenderStats stats;
    Clock::time_point lastPaint{};
    QPointF lastMouse;
    QOpenGLContext* watchedContext = nullptr;

    bool initGL();
    void destroyGL();
    void upload(const PreparedFrame& p);
    LightParams light() const;
    // The drawn frame's key light (its scene's Output node): unit direction, ambient share, the
    // key light's and the sky's colours (finite, at least 0).
    QVector3D keyDirection() const;
    float ambientLight() const;
    QVector3D keyColor() const;
    QVector3D skyColor() const;
    pyro::Vec3 lightGuideDirection() const {
        if (draggingLight) return dragLight;
        if (pyro::usableDirection(editedLight)) return pyro::normalized(editedLight);
        const QVector3D d = keyDirection();
        return {d.x(), d.y(), d.z()};
    }
    bool ensureTarget(HdrTarget& t, const QSize& px, int colors = 3);
    void releaseTarget(HdrTarget& t);
    // Draws into `target` (resized to px), then resolves into the framebuffer bound on entry,
    // whose size is `out` (px scaled up bilinearly when smaller). When px is smaller and the
    // frame is opaque, the ground and bodies are drawn at `out` into opaqueTarget instead, and
    // only their depth goes into `target`, for the particles' depth test.
    bool drawScene(const QSize& px, const QSize& out, bool transparent, HdrTarget& target);
    // proj: the camera's projection; px: the target's size.
    void drawParticles(const QMatrix4x4& vp, const QMatrix4x4& proj, const QSize& px, const LightParams& L);
    // The guard band (pixels on each side) with which the sprites can be drawn as points, or -1
    // when some sprite may be larger than the largest point (or points are off). largestSize:
    // the largest sprite's size (m); pixelsPerMetre: pixels per metre of size at unit depth.
    int pointGuardBand(float largestSize, float pixelsPerMetre, const QMatrix4x4& proj, const QSize& px) const;
    void drawSpheres(const QMatrix4x4& vp, const LightParams& L);
    void drawGround(const QMatrix4x4& vp, const LightParams& L);
    // scale: drawn pixels per output pixel (the preview resolution), for the points' size.
    void drawDebug(const QMatrix4x4& vp, float scale);
    void drawGuides(const QMatrix4x4& vp);
    void drawOverlay(QPainter& p);
    void drawFlipbookFrame(QPainter& p, const QSize& widget);  // setShowFlipbookFrame

    ViewKey viewKey() const {
        const QVector3D e = camera.eye(), f = camera.forward();
        return {{e.x(), e.y(), e.z()}, {f.x(), f.y(), f.z()}};
    }
    PrepOptions options() const {
        return {debug == DebugView::Vortons, debug == DebugView::VelocitySlice};
    }
    void requestPrep() {
        if (!snapshot) return;
        requestedView = viewKey();
        preparer->request(snapshot, requestedView, options());
        requestPending = true;
    }
    // Re-sort when the camera has moved enough to change the back-to-front order visibly.
    void cameraMoved() {
        const ViewKey v = viewKey();
        const float turn = 1.0f - pyro::dot(v.forward, requestedView.forward);
        const float moved = pyro::length(v.eye - requestedView.eye);
        if (turn > 1e-4f || moved > 0.01f * camera.distance) requestPrep();
        q->update();
        Q_EMIT q->cameraChanged();
    }
};

// ---- GL resources ------------------------------------------------------------------------

// define: a line inserted after each source's #version line (empty for none).
static std::unique_ptr<QOpenGLShaderProgram> makeProgram(const char* vs, const char* fs, QString& error,
                                                         const char* define = "") {
    auto withDefine = [define](const char* src) {
        QByteArray s(src);
        const qsizetype eol = s.indexOf('\n');
        return eol < 0 ? s : s.insert(eol + 1, define);
    };
    auto p = std::make_unique<QOpenGLShaderProgram>();
    if (!p->addShaderFromSourceCode(QOpenGLShader::Vertex, withDefine(vs)) ||
        !p->addShaderFromSourceCode(QOpenGLShader::Fragment, withDefine(fs)) || !p->link()) {
        error += p->log();
        return nullptr;
    }
    return p;
}

bool ViewportWidget::Impl::initGL() {
    QOpenGLContext* ctx = QOpenGLContext::currentContext();
    const QSurfaceFormat f = ctx ? ctx->format() : QSurfaceFormat();
    if (!ctx || f.version() < qMakePair(3, 3) || !initializeOpenGLFunctions()) {
        glFailed = true;
        glError = QStringLiteral("OpenGL 3.3 core is not available (got %1.%2)")
                      .arg(f.majorVersion())
                      .arg(f.minorVersion());
        return false;
    }
    stats.glRenderer = QString::fromLatin1(reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    particleProg = makeProgram(shaders::kParticleVertex, shaders::kParticleFragment, glError);
    particlePointProg = makeProgram(shaders::kParticleVertex, shaders::kParticleFragment, glError, shaders::kPointSpritesDefine);
    sphereProg = makeProgram(shaders::kSphereVertex, shaders::kSphereFragment, glError);
    groundProg = makeProgram(shaders::kGroundVertex, shaders::kGroundFragment, glError);
    lineProg = makeProgram(shaders::kLineVertex, shaders::kLineFragment, glError);
    pointProg = makeProgram(shaders::kPointVertex, shaders::kPointFragment, glError);
    resolveProg = makeProgram(shaders::kResolveVertex, shaders::kResolveFragment, glError);
    if (!particleProg || !particlePointProg || !sphereProg || !groundProg || !lineProg || !pointProg || !resolveProg) {
        glFailed = true;
        glError = QStringLiteral("Viewport shaders failed to build: ") + glError;
        return false;
    }

    // One unit quad shared by billboards and the ground.
    const float quad[8] = {-1, -1, 1, -1, -1, 1, 1, 1};
    glGenBuffers(1, &quadVbo);
    glBindBuffer(GL_ARRAY_BUFFER, quadVbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);

    // A billboard is one triangle around its round sprite: the equilateral triangle whose inscribed
    // circle is the unit circle (corners at distance 2 from the centre). It covers 1.3x the
    // quad's area, whose fragments outside the circle the fragment stage discards, with one
    // triangle instead of two: under llvmpipe the per-triangle setup was most of a sprite's cost
    // when its fragments are few (docs/performance.md, "Viewport").
    const float sprite[6] = {0.0f, 2.0f, -1.7320508f, -1.0f, 1.7320508f, -1.0f};
    glGenBuffers(1, &spriteVbo);
    glBindBuffer(GL_ARRAY_BUFFER, spriteVbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof sprite, sprite, GL_STATIC_DRAW);

    // Billboards: corner per vertex, one sprite's tracer attributes and layer per instance.
    glGenVertexArrays(1, &particleVao);
    glBindVertexArray(particleVao);
    glBindBuffer(GL_ARRAY_BUFFER, spriteVbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    glGenBuffers(1, &instanceVbo);
    // The sprite attributes (locations 1-5) from the instance buffer, one set per `divisor`
    // instances (0: per vertex).
    auto spriteAttributes = [this](GLuint divisor) {
        glBindBuffer(GL_ARRAY_BUFFER, instanceVbo);
        const GLsizei stride = sizeof(SpriteInstance);
        auto field = [](std::size_t offset) { return reinterpret_cast<void*>(offsetof(SpriteInstance, tracer) + offset); };
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, field(offsetof(TracerInstance, x)));
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, field(offsetof(TracerInstance, fuel)));
        glEnableVertexAttribArray(3);
        glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, field(offsetof(TracerInstance, temperature)));
        glEnableVertexAttribArray(4);
        glVertexAttribIPointer(4, 1, GL_UNSIGNED_INT, stride, reinterpret_cast<void*>(offsetof(SpriteInstance, layer)));
        glEnableVertexAttribArray(5);
        glVertexAttribPointer(5, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(SpriteInstance, keyLight)));
        for (GLuint a = 1; a <= 5; ++a) glVertexAttribDivisor(a, divisor);
    };
    spriteAttributes(1);  // one sprite per instance

    // Point sprites: the same attributes, one vertex per sprite.
    glGenVertexArrays(1, &particlePointVao);
    glBindVertexArray(particlePointVao);
    spriteAttributes(0);
    GLfloat pointRange[2] = {1.0f, 1.0f};
    glGetFloatv(GL_POINT_SIZE_RANGE, pointRange);
    stats.maxPointSize = pointRange[1];
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);

    // Ground: the same quad.
    glGenVertexArrays(1, &groundVao);
    glBindVertexArray(groundVao);
    glBindBuffer(GL_ARRAY_BUFFER, quadVbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);

    // Sphere: a UV sphere, instanced per body (centre+radius, temperature).
    {
        const int stacks = 18, slices = 32;
        std::vector<float> v;
        std::vector<GLushort> idx;
        for (int i = 0; i <= stacks; ++i) {
            const float th = 3.14159265f * float(i) / float(stacks);
            for (int j = 0; j <= slices; ++j) {
                const float ph = 6.2831853f * float(j) / float(slices);
                v.insert(v.end(), {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)});
            }
        }
        for (int i = 0; i < stacks; ++i)
            for (int j = 0; j < slices; ++j) {
                const GLushort a = GLushort(i * (slices + 1) + j), b = GLushort(a + slices + 1);
                idx.insert(idx.end(), {a, b, GLushort(a + 1), GLushort(a + 1), b, GLushort(b + 1)});
            }
        sphereIndexCount = GLsizei(idx.size());
        glGenVertexArrays(1, &sphereVao);
        glBindVertexArray(sphereVao);
        glGenBuffers(1, &sphereVbo);
        glBindBuffer(GL_ARRAY_BUFFER, sphereVbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
        glGenBuffers(1, &sphereIbo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphereIbo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(GLushort)), idx.data(), GL_STATIC_DRAW);
        glGenBuffers(1, &sphereInstVbo);
        glBindBuffer(GL_ARRAY_BUFFER, sphereInstVbo);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
        glVertexAttribDivisor(1, 1);
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(4 * sizeof(float)));
        glVertexAttribDivisor(2, 1);
    }

    // Debug lines and guides (lineProg): x y z r g b per vertex.
    auto makeLines = [this](GLuint& vao, GLuint& vbo) {
        glGenVertexArrays(1, &vao);
        glBindVertexArray(vao);
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    };
    makeLines(lineVao, lineVbo);
    makeLines(guideVao, guideVbo);
    guidesDirty = true;
    // Debug points.
    glGenVertexArrays(1, &pointVao);
    glBindVertexArray(pointVao);
    glGenBuffers(1, &pointVbo);
    glBindBuffer(GL_ARRAY_BUFFER, pointVbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    glBindVertexArray(0);

    glGenVertexArrays(1, &resolveVao);  // the resolve triangle needs no attributes
    glBindVertexArray(0);

    glGenQueries(2, timerQuery);
    glReady = true;
    stats.glOk = true;
    return true;
}

void ViewportWidget::Impl::destroyGL() {
    if (!glReady) return;
    glDeleteQueries(2, timerQuery);
    const GLuint buffers[] = {quadVbo, spriteVbo, instanceVbo, sphereVbo, sphereIbo, sphereInstVbo, lineVbo, guideVbo, pointVbo};
    glDeleteBuffers(GLsizei(std::size(buffers)), buffers);
    const GLuint arrays[] = {particleVao, particlePointVao, sphereVao, groundVao, lineVao, guideVao, pointVao, resolveVao};
    glDeleteVertexArrays(GLsizei(std::size(arrays)), arrays);
    releaseTarget(widgetTarget);
    releaseTarget(imageTarget);
    releaseTarget(opaqueTarget);
    resolveProg.reset();
    particleProg.reset();
    particlePointProg.reset();
    sphereProg.reset();
    groundProg.reset();
    lineProg.reset();
    pointProg.reset();
    glReady = false;
    uploaded.reset();
    instanceCapacity = 0;
}

void ViewportWidget::Impl::releaseTarget(HdrTarget& t) {
    if (t.fbo) glDeleteFramebuffers(1, &t.fbo);
    if (t.depth) glDeleteRenderbuffers(1, &t.depth);
    if (t.color[0]) glDeleteTextures(3, t.color);
    t = HdrTarget{};
}

bool ViewportWidget::Impl::ensureTarget(HdrTarget& t, const QSize& px, int colors) {
    if (t.fbo && t.size == px && t.colors == colors) return true;
    releaseTarget(t);
    GLint previous = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
    glGenFramebuffers(1, &t.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glGenTextures(colors, t.color);
    // The scene needs no more than the 8 bits it is shown with; the flame light and weight
    // must not clamp at 1, so they are half floats (measured under llvmpipe: the cheapest set
    // that keeps the flame unclamped).
    const GLenum formats[3] = {GL_RGBA8, GL_RGBA16F, GL_R16F};
    for (int i = 0; i < colors; ++i) {
        glBindTexture(GL_TEXTURE_2D, t.color[i]);
        glTexImage2D(GL_TEXTURE_2D, 0, GLint(formats[i]), px.width(), px.height(), 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     nullptr);
        // Linear: the resolve samples at output pixel centres, which are texel centres (exact
        // texels) at full resolution and bilinear between texels below it.
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D, t.color[i], 0);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenRenderbuffers(1, &t.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, px.width(), px.height());
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, t.depth);
    const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
    if (!complete) {
        releaseTarget(t);
        return false;
    }
    t.size = px;
    t.colors = colors;
    return true;
}

void ViewportWidget::Impl::upload(const PreparedFrame& p) {
    const auto t0 = Clock::now();
    const std::size_t bytes = p.sprites.size() * sizeof(SpriteInstance);
    glBindBuffer(GL_ARRAY_BUFFER, instanceVbo);
    if (bytes > instanceCapacity) {
        instanceCapacity = std::max<std::size_t>(bytes + bytes / 4, 64 * 1024);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(instanceCapacity), nullptr, GL_STREAM_DRAW);
    } else {
        // Orphan the old storage so the driver need not wait for draws still reading it.
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(instanceCapacity), nullptr, GL_STREAM_DRAW);
    }
    if (bytes) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), p.sprites.data());

    if (p.snapshot) {
        std::vector<float> b;
        for (const auto& body : p.snapshot->bodies)
            b.insert(b.end(), {body.position.x, body.position.y, body.position.z, body.radius, body.temperature});
        glBindBuffer(GL_ARRAY_BUFFER, sphereInstVbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(b.size() * sizeof(float)), b.empty() ? nullptr : b.data(),
                     GL_STREAM_DRAW);
    }
    glBindBuffer(GL_ARRAY_BUFFER, lineVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(p.sliceLines.size() * sizeof(float)),
                 p.sliceLines.empty() ? nullptr : p.sliceLines.data(), GL_STREAM_DRAW);
    lineVertexCount = GLsizei(p.sliceLines.size() / 6);
    glBindBuffer(GL_ARRAY_BUFFER, pointVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(p.vortonPoints.size() * sizeof(float)),
                 p.vortonPoints.empty() ? nullptr : p.vortonPoints.data(), GL_STREAM_DRAW);
    pointCount = GLsizei(p.vortonPoints.size() / 4);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    stats.uploadMs = msSince(t0);
    stats.prepMs = p.prepMs;
    stats.drawnTracers = p.tracers.size();
    stats.drawnSprites = p.sprites.size();
    stats.layers = int(p.layers.size());
}

LightParams ViewportWidget::Impl::light() const {
    LightParams L;
    if (!uploaded) return L;
    const double t = uploaded->snapshot ? uploaded->snapshot->diagnostics.time : 0.0;
    const float spread = std::max(uploaded->flameSpread, 0.05f);
    const pyro::Vec3 p = uploaded->lightPosition + wander(t) * (0.15f * spread);
    L.position = QVector3D(p.x, p.y, p.z);
    L.intensity = uploaded->lightStrength * flicker(t);
    L.range = std::max(0.35f, 4.0f * spread);
    return L;
}

QVector3D ViewportWidget::Impl::keyDirection() const {
    const pyro::nodes::Lighting lighting = uploaded && uploaded->snapshot ? uploaded->snapshot->lighting : pyro::nodes::Lighting{};
    const pyro::Vec3 d = pyro::usableDirection(lighting.keyDirection) ? pyro::normalized(lighting.keyDirection)
                                                                     : pyro::normalized(pyro::nodes::Lighting{}.keyDirection);
    return QVector3D(d.x, d.y, d.z);
}

float ViewportWidget::Impl::ambientLight() const {
    const float a = uploaded && uploaded->snapshot ? uploaded->snapshot->lighting.ambient : 1.0f;
    return std::isfinite(a) ? std::clamp(a, 0.0f, 1.0f) : 1.0f;
}

namespace {
QVector3D lightColor(const pyro::nodes::Color& c) {
    auto channel = [](float v) { return std::isfinite(v) ? std::max(v, 0.0f) : 1.0f; };
    return QVector3D(channel(c.r), channel(c.g), channel(c.b));
}
}  // namespace

QVector3D ViewportWidget::Impl::keyColor() const {
    return lightColor(uploaded && uploaded->snapshot ? uploaded->snapshot->lighting.keyColor : pyro::nodes::Color{});
}

QVector3D ViewportWidget::Impl::skyColor() const {
    return lightColor(uploaded && uploaded->snapshot ? uploaded->snapshot->lighting.skyColor : pyro::nodes::Color{});
}

void ViewportWidget::Impl::drawGround(const QMatrix4x4& vp, const LightParams& L) {
    // Minor grid lines every 0.25 m, coarser by powers of 4 as the camera backs away.
    const float k = std::max(0.0f, std::ceil(std::log(camera.distance / 8.0f) / std::log(4.0f)));
    const float minorSpacing = 0.25f * std::pow(4.0f, k);
    groundProg->bind();
    groundProg->setUniformValue("uViewProj", vp);
    const QVector3D c(std::round(camera.target.x() / (4 * minorSpacing)) * 4 * minorSpacing, 0.0f,
                      std::round(camera.target.z() / (4 * minorSpacing)) * 4 * minorSpacing);
    groundProg->setUniformValue("uCenter", c);
    groundProg->setUniformValue("uHalfSize", std::max(4.0f, camera.distance * 2.5f));
    groundProg->setUniformValue("uSpacing", minorSpacing);
    groundProg->setUniformValue("uLightPos", L.position);
    groundProg->setUniformValue("uLightColor", L.color);
    groundProg->setUniformValue("uLightIntensity", L.intensity);
    groundProg->setUniformValue("uLightRange", L.range);
    glBindVertexArray(groundVao);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

void ViewportWidget::Impl::drawSpheres(const QMatrix4x4& vp, const LightParams& L) {
    if (!uploaded || !uploaded->snapshot || uploaded->snapshot->bodies.empty()) return;
    sphereProg->bind();
    sphereProg->setUniformValue("uViewProj", vp);
    sphereProg->setUniformValue("uEye", camera.eye());
    sphereProg->setUniformValue("uKeyDir", keyDirection());
    sphereProg->setUniformValue("uKeyColor", keyColor());
    sphereProg->setUniformValue("uSkyColor", skyColor());
    sphereProg->setUniformValue("uLightPos", L.position);
    sphereProg->setUniformValue("uLightColor", L.color);
    sphereProg->setUniformValue("uLightIntensity", L.intensity);
    sphereProg->setUniformValue("uLightRange", L.range);
    glBindVertexArray(sphereVao);
    glDrawElementsInstanced(GL_TRIANGLES, sphereIndexCount, GL_UNSIGNED_SHORT, nullptr,
                            GLsizei(uploaded->snapshot->bodies.size()));
}

int ViewportWidget::Impl::pointGuardBand(float largestSize, float pixelsPerMetre, const QMatrix4x4& proj,
                                         const QSize& px) const {
    if (!pointSprites || !uploaded) return -1;
    const float maxPointSize = stats.maxPointSize;
    // The nearest sprite is at least this far from the eye: the preparer's nearest distance
    // less how far the eye has moved since (the frame may have been sorted for an earlier view).
    const pyro::Vec3 eye{camera.eye().x(), camera.eye().y(), camera.eye().z()};
    const float nearest = uploaded->nearestDistance - pyro::length(eye - uploaded->view.eye);
    // A sprite that can reach the frame lies within the view's corners widened by the guard
    // band, at most half the largest point; its depth is then at least its distance times the
    // cosine of that corner's angle from the view axis.
    const float guard = 0.5f * maxPointSize;
    const float tx = (1.0f + 2.0f * guard / float(px.width())) / proj(0, 0);
    const float ty = (1.0f + 2.0f * guard / float(px.height())) / proj(1, 1);
    const float depth = nearest / std::sqrt(1.0f + tx * tx + ty * ty);
    if (!(depth > 0.0f)) return -1;
    const float largest = largestSize * pixelsPerMetre / depth;  // pixels, the largest sprite's diameter
    if (!(largest <= maxPointSize)) return -1;
    const int band = int(std::ceil(0.5f * largest)) + 1;
    if (px.width() + 2 * band > maxViewport[0] || px.height() + 2 * band > maxViewport[1]) return -1;
    return band;
}

void ViewportWidget::Impl::drawParticles(const QMatrix4x4& vp, const QMatrix4x4& proj, const QSize& px,
                                         const LightParams& L) {
    stats.pointSprites = false;
    if (!uploaded || uploaded->sprites.empty() || uploaded->layers.empty()) return;
    const int n = int(uploaded->layers.size());
    GLint species[kMaxRenderLayers] = {}, additive[kMaxRenderLayers] = {}, ramp[kMaxRenderLayers] = {};
    QVector3D color[kMaxRenderLayers], rampParams[kMaxRenderLayers];
    GLfloat gain[kMaxRenderLayers] = {}, size[kMaxRenderLayers] = {};
    for (int i = 0; i < n; ++i) {
        const auto& layer = uploaded->layers[std::size_t(i)];
        species[i] = layer.species == pyro::nodes::Species::Fuel ? 0 : (layer.species == pyro::nodes::Species::Flame ? 1 : 2);
        additive[i] = layer.blend == pyro::nodes::BlendMode::Additive ? 1 : 0;
        ramp[i] = layer.colorMode == pyro::nodes::ColorMode::TemperatureRamp ? 1 : 0;
        color[i] = QVector3D(layer.color.r, layer.color.g, layer.color.b);
        gain[i] = std::isfinite(layer.gain) ? layer.gain : 0.0f;
        size[i] = std::isfinite(layer.particleSize) ? std::max(0.0f, layer.particleSize) : 0.0f;
        rampParams[i] = QVector3D(layer.rampLow, layer.rampHigh, layer.blueCore ? 1.0f : 0.0f);
    }
    // Points where every sprite fits in one, else triangles. A point has one vertex and a
    // smaller square than the triangle: under llvmpipe 1.2-1.3x faster at full resolution and
    // about 1.1x below it (docs/performance.md, "Viewport"). The vertex stage varies a layer's
    // size by up to 1.15x.
    const float largestSize = 1.15f * *std::max_element(size, size + n);  // m
    const float pixelsPerMetre = proj(1, 1) * 0.5f * float(px.height());
    const int band = pointGuardBand(largestSize, pixelsPerMetre, proj, px);
    const bool points = band >= 0;
    QOpenGLShaderProgram* const prog = points ? particlePointProg.get() : particleProg.get();
    prog->bind();
    prog->setUniformValue("uViewProj", vp);
    prog->setUniformValue("uCamRight", camera.right());
    prog->setUniformValue("uCamUp", camera.up());
    prog->setUniformValueArray("uSpecies", species, n);
    prog->setUniformValueArray("uAdditive", additive, n);
    prog->setUniformValueArray("uRampMode", ramp, n);
    prog->setUniformValueArray("uColor", color, n);
    prog->setUniformValueArray("uGain", gain, n, 1);
    prog->setUniformValueArray("uSize", size, n, 1);
    prog->setUniformValueArray("uRamp", rampParams, n);
    prog->setUniformValue("uLightPos", L.position);
    prog->setUniformValue("uLightColor", L.color);
    prog->setUniformValue("uLightIntensity", L.intensity);
    prog->setUniformValue("uLightRange", L.range);
    prog->setUniformValue("uVisibleStrength", kVisibleStrength);
    prog->setUniformValue("uAmbient", ambientLight());
    prog->setUniformValue("uKeyColor", keyColor());
    prog->setUniformValue("uSkyColor", skyColor());

    // Premultiplied "over" for colour in all three targets; alpha keeps the transmittance.
    const GLenum all[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(3, all);
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    // The sprites back to front, each tracer's visible layers together.
    if (points) {
        // The viewport grows by the band on each side, and the positions shrink to match, so the
        // frame's pixels stay where they were: a point centred in the band is kept (a point is
        // clipped by its centre) and draws its part inside the frame.
        const float w = float(px.width() + 2 * band), h = float(px.height() + 2 * band);
        prog->setUniformValue("uPixelsPerMetre", pixelsPerMetre);
        prog->setUniformValue("uGuardScale", QVector2D(float(px.width()) / w, float(px.height()) / h));
        glViewport(-band, -band, GLsizei(w), GLsizei(h));
        glEnable(GL_PROGRAM_POINT_SIZE);
        glBindVertexArray(particlePointVao);
        glDrawArrays(GL_POINTS, 0, GLsizei(uploaded->sprites.size()));
        glDisable(GL_PROGRAM_POINT_SIZE);
        glViewport(0, 0, px.width(), px.height());
    } else {
        glBindVertexArray(particleVao);
        glDrawArraysInstanced(GL_TRIANGLES, 0, 3, GLsizei(uploaded->sprites.size()));  // one instance per sprite
    }
    stats.pointSprites = points;
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    const GLenum sceneOnly = GL_COLOR_ATTACHMENT0;
    glDrawBuffers(1, &sceneOnly);
}

void ViewportWidget::Impl::drawDebug(const QMatrix4x4& vp, float scale) {
    if (debug == DebugView::Vortons && pointCount > 0) {
        pointProg->bind();
        pointProg->setUniformValue("uViewProj", vp);
        pointProg->setUniformValue("uMaxOmega", uploaded ? uploaded->maxVorticity : 1.0f);
        pointProg->setUniformValue("uPointSize", std::max(1.0f, 5.0f * float(q->devicePixelRatioF()) * scale));
        glEnable(GL_PROGRAM_POINT_SIZE);
        glBindVertexArray(pointVao);
        glDrawArrays(GL_POINTS, 0, pointCount);
        glDisable(GL_PROGRAM_POINT_SIZE);
    }
    if (debug == DebugView::VelocitySlice && lineVertexCount > 0) {
        lineProg->bind();
        lineProg->setUniformValue("uViewProj", vp);
        glBindVertexArray(lineVao);
        glDrawArrays(GL_LINES, 0, lineVertexCount);
    }
}

void ViewportWidget::Impl::drawGuides(const QMatrix4x4& vp) {
    // The key light's guide follows the camera (it sits at the target, sized by the distance), so
    // it is rebuilt each frame it is drawn: a few hundred floats.
    std::vector<float> light;
    if (keyLightGuide || draggingLight) {
        const QVector3D c = keyColor();
        const float peak = std::max({c.x(), c.y(), c.z()});
        const GuideColor color = peak > 0.0f && std::isfinite(peak) ? GuideColor{c.x() / peak, c.y() / peak, c.z() / peak}
                                                                    : GuideColor{};
        const QVector3D t = camera.target;
        addKeyLightGuide(light, {t.x(), t.y(), t.z()}, lightGuideDirection(), 0.3f * camera.distance, color);
    }
    if (guidesDirty || !light.empty() || lightGuideUploaded) {
        light.insert(light.begin(), guides.begin(), guides.end());
        glBindBuffer(GL_ARRAY_BUFFER, guideVbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(light.size() * sizeof(float)), light.data(), GL_DYNAMIC_DRAW);
        guideVertexCount = GLsizei(light.size() / 6);
        lightGuideUploaded = light.size() > guides.size();
        guidesDirty = false;
    }
    if (guideVertexCount == 0) return;
    lineProg->bind();
    lineProg->setUniformValue("uViewProj", vp);
    glBindVertexArray(guideVao);
    // On top of everything: a ring lying on the ground would fight the ground's depth, and a guide
    // is there to be seen through the ground and the bodies as through the fire.
    glDisable(GL_DEPTH_TEST);
    glDrawArrays(GL_LINES, 0, guideVertexCount);
    glEnable(GL_DEPTH_TEST);
}

bool ViewportWidget::Impl::drawScene(const QSize& px, const QSize& out, bool transparent, HdrTarget& target) {
    GLint destination = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &destination);
    // Below full resolution the opaque geometry is drawn at the output's size (see the file's
    // head); a frame without any (transparent, or ground and bodies hidden) needs no second target.
    const bool split = !transparent && px != out && (ground || bodies);
    if (!ensureTarget(target, px)) return false;
    if (split && !ensureTarget(opaqueTarget, out, 1)) return false;
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_BLEND);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    const GLenum sceneOnly = GL_COLOR_ATTACHMENT0;
    const GLfloat backgroundColor[4] = {float(background.redF()), float(background.greenF()), float(background.blueF()), 1.0f};
    const GLfloat zero[4] = {0, 0, 0, 0};

    // The output's aspect (a scaled size rounds each axis on its own).
    const QMatrix4x4 proj = camera.projection(float(out.width()) / float(std::max(1, out.height())));
    const QMatrix4x4 vp = proj * camera.view();
    const LightParams L = light();
    auto drawOpaque = [&] {
        if (ground) drawGround(vp, L);
        if (bodies) drawSpheres(vp, L);
    };
    if (split) {
        glBindFramebuffer(GL_FRAMEBUFFER, opaqueTarget.fbo);
        glViewport(0, 0, out.width(), out.height());
        glDrawBuffers(1, &sceneOnly);
        glClearBufferfv(GL_COLOR, 0, backgroundColor);
        glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
        glEnable(GL_DEPTH_TEST);
        drawOpaque();
    }

    glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
    glViewport(0, 0, px.width(), px.height());
    // Scene: the background colour (none when transparent or split: the resolve lays this
    // layer over the opaque target), transmittance 1; flame light and weight 0.
    const GLenum all[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(3, all);
    const GLfloat clearScene[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    glClearBufferfv(GL_COLOR, 0, transparent || split ? clearScene : backgroundColor);
    glClearBufferfv(GL_COLOR, 1, zero);
    glClearBufferfv(GL_COLOR, 2, zero);
    glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
    glDrawBuffers(1, &sceneOnly);
    glEnable(GL_DEPTH_TEST);
    if (split) {
        // Only the depth, so the particles behind the ground and bodies are hidden as at full size.
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        drawOpaque();
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    } else if (!transparent) {
        drawOpaque();
    }
    drawParticles(vp, proj, px, L);
    if (!transparent) {
        // Split, the debug overlay is opaque in the particles' layer: its colour, transmittance 0.
        if (split) {
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_ONE, GL_ZERO, GL_ZERO, GL_ZERO);
        }
        drawDebug(vp, float(px.width()) / float(std::max(1, out.width())));
        if (paintingWidget) drawGuides(vp);  // the widget's view only: not in images or flipbooks
        glDisable(GL_BLEND);
    }
    glDisable(GL_DEPTH_TEST);

    // Resolve into the destination: scene + toned flame light.
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(destination));
    glViewport(0, 0, out.width(), out.height());
    resolveProg->bind();
    for (int i = 0; i < 4; ++i) {
        glActiveTexture(GLenum(GL_TEXTURE0 + i));
        glBindTexture(GL_TEXTURE_2D, i < 3 ? target.color[i] : split ? opaqueTarget.color[0] : 0);
    }
    resolveProg->setUniformValue("uScene", 0);
    resolveProg->setUniformValue("uFlame", 1);
    resolveProg->setUniformValue("uWeight", 2);
    resolveProg->setUniformValue("uOpaque", 3);
    resolveProg->setUniformValue("uSplit", split ? 1 : 0);
    resolveProg->setUniformValue("uOutSize", QVector2D(float(out.width()), float(out.height())));
    resolveProg->setUniformValue("uTransparent", transparent ? 1 : 0);
    resolveProg->setUniformValue("uKnee", kFlameKnee);
    resolveProg->setUniformValue("uCeiling", kFlameCeiling);
    glBindVertexArray(resolveVao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    for (int i = 3; i >= 0; --i) {
        glActiveTexture(GLenum(GL_TEXTURE0 + i));
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    return true;
}

void ViewportWidget::Impl::drawFlipbookFrame(QPainter& p, const QSize& widget) {
    const QRectF frame = ViewportWidget::flipbookFrame(widget);
    const QRectF all(QPointF(0, 0), QSizeF(widget));
    QPainterPath outside;
    outside.addRect(all);
    QPainterPath inside;
    inside.addRect(frame);
    p.fillPath(outside.subtracted(inside), QColor(0, 0, 0, 130));
    QPen pen(QColor(235, 235, 240, 200));
    pen.setStyle(Qt::DashLine);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawRect(frame.adjusted(0.5, 0.5, -0.5, -0.5));
    QFont font = p.font();
    font.setPointSizeF(8.5);
    p.setFont(font);
    const QFontMetrics fm(font);
    p.drawText(QPointF(frame.right() - fm.horizontalAdvance(QStringLiteral("flipbook cell")) - 6, frame.bottom() - 6),
               QStringLiteral("flipbook cell"));
}

void ViewportWidget::Impl::drawOverlay(QPainter& p) {
    QStringList lines;
    if (glFailed) {
        lines << glError;
    } else if (!snapshot) {
        lines << QStringLiteral("No simulation frame yet");
    } else {
        const FrameSnapshot& s = *snapshot;
        lines << QStringLiteral("frame %1   t = %2 s").arg(s.frame).arg(s.diagnostics.time, 0, 'f', 2);
        lines << QStringLiteral("sim %1 ms/step (%2 substep%3)")
                     .arg(s.simMs, 0, 'f', 2)
                     .arg(s.diagnostics.substeps)
                     .arg(s.diagnostics.substeps == 1 ? "" : "s");
        QString gpu = stats.gpuMs >= 0.0 ? QStringLiteral("%1").arg(stats.gpuMs, 0, 'f', 1) : QStringLiteral("?");
        lines << QStringLiteral("render %1 ms GL, %2 ms CPU, %3 fps").arg(gpu).arg(stats.cpuMs, 0, 'f', 1).arg(stats.fps, 0, 'f', 0);
        if (renderScale < 1.0)
            lines << QStringLiteral("preview %1x%2 (%3%%4)")
                         .arg(stats.renderSize.width())
                         .arg(stats.renderSize.height())
                         .arg(int(std::lround(renderScale * 100.0)))
                         .arg(autoScale ? QStringLiteral(", auto") : QString());
        lines << QStringLiteral("vortons %1   tracers %2 (%3 drawn)")
                     .arg(s.vortonPosition.size())
                     .arg(s.tracerPosition.size())
                     .arg(stats.drawnTracers);
        if (debug == DebugView::Vortons && uploaded)
            lines << QStringLiteral("vortons coloured by |w|, max %1 1/s").arg(uploaded->maxVorticity, 0, 'g', 3);
        if (debug == DebugView::VelocitySlice && uploaded)
            lines << QStringLiteral("velocity slice z = mid, max %1 m/s").arg(uploaded->maxSliceSpeed, 0, 'g', 3);
        for (const auto& w : s.diagnostics.warnings) lines << QString::fromStdString(w);
    }
    if (draggingLight) {
        constexpr double kDeg = 57.29577951308232;
        lines << QStringLiteral("key light: azimuth %1°, elevation %2°")
                     .arg(std::lround(std::atan2(double(dragLight.z), double(dragLight.x)) * kDeg))
                     .arg(std::lround(std::asin(std::clamp(double(dragLight.y), -1.0, 1.0)) * kDeg));
    }
    QFont font = p.font();
    font.setPointSizeF(9.0);
    p.setFont(font);
    const QFontMetrics fm(font);
    int width = 0;
    for (const auto& l : lines) width = std::max(width, fm.horizontalAdvance(l));
    const QRect box(8, 8, width + 16, fm.height() * int(lines.size()) + 10);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 140));
    p.drawRoundedRect(box, 4, 4);
    p.setPen(QColor(230, 230, 235));
    int y = box.top() + 5 + fm.ascent();
    for (const auto& l : lines) {
        p.drawText(box.left() + 8, y, l);
        y += fm.height();
    }
}

// ---- ViewportWidget ----------------------------------------------------------------------

QSurfaceFormat ViewportWidget::surfaceFormat() {
    QSurfaceFormat f;
    f.setRenderableType(QSurfaceFormat::OpenGL);
    f.setVersion(3, 3);
    f.setProfile(QSurfaceFormat::CoreProfile);
    f.setDepthBufferSize(24);
    f.setStencilBufferSize(8);
    f.setAlphaBufferSize(8);
    return f;
}

QString ViewportWidget::openGlProblem() {
    QOpenGLContext context;
    context.setFormat(surfaceFormat());
    if (!context.create()) return tr("this display offers no OpenGL context");
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!surface.isValid() || !context.makeCurrent(&surface)) return tr("an OpenGL context was created but could not be used");
    const QSurfaceFormat got = context.format();
    context.doneCurrent();
    if (got.renderableType() == QSurfaceFormat::OpenGLES)
        return tr("this display offers OpenGL ES %1.%2, and the viewport needs desktop OpenGL 3.3")
            .arg(got.majorVersion())
            .arg(got.minorVersion());
    if (got.version() < qMakePair(3, 3))
        return tr("this display offers OpenGL %1.%2, and the viewport needs 3.3").arg(got.majorVersion()).arg(got.minorVersion());
    return {};
}

ViewportWidget::ViewportWidget(QWidget* parent) : QOpenGLWidget(parent), d_(std::make_unique<Impl>()) {
    d_->q = this;
    setFormat(surfaceFormat());
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(160, 120);
    d_->preparer = std::make_unique<FramePreparer>([this] {
        // Worker thread: hop to the GUI thread; dropped if the widget is gone.
        QMetaObject::invokeMethod(this, [this] { update(); }, Qt::QueuedConnection);
    });
}

ViewportWidget::~ViewportWidget() {
    d_->preparer.reset();  // joins the worker before anything it could call back into goes away
    if (d_->glReady && context()) {
        makeCurrent();
        d_->destroyGL();
        doneCurrent();
    }
}

void ViewportWidget::setController(SimulationController* controller) {
    if (d_->controller) disconnect(d_->controller, nullptr, this, nullptr);
    d_->controller = controller;
    if (!controller) return;
    controller->setVelocityWanted(d_->debug == DebugView::VelocitySlice);
    connect(controller, &SimulationController::frameReady, this, [this] {
        if (!d_->controller) return;
        auto s = d_->controller->latest();
        if (s && s != d_->snapshot) {
            d_->snapshot = std::move(s);
            d_->requestPrep();
        }
    });
    if (auto s = controller->latest()) setSnapshot(std::move(s));
}

void ViewportWidget::setSnapshot(std::shared_ptr<const FrameSnapshot> snapshot) {
    d_->snapshot = std::move(snapshot);
    d_->requestPrep();
    update();
}

std::shared_ptr<const FrameSnapshot> ViewportWidget::snapshot() const { return d_->snapshot; }

void ViewportWidget::setDebugView(DebugView view) {
    if (view == d_->debug) return;
    d_->debug = view;
    if (d_->controller) d_->controller->setVelocityWanted(view == DebugView::VelocitySlice);
    d_->requestPrep();
    update();
}

DebugView ViewportWidget::debugView() const { return d_->debug; }

void ViewportWidget::setShowOverlay(bool show) {
    d_->overlay = show;
    update();
}

bool ViewportWidget::showOverlay() const { return d_->overlay; }

void ViewportWidget::setShowGround(bool show) {
    d_->ground = show;
    update();
}

void ViewportWidget::setGuideLines(std::vector<float> lines) {
    if (lines.size() % 12 != 0) lines.resize(lines.size() - lines.size() % 12);  // whole segments only
    if (lines == d_->guides) return;
    d_->guides = std::move(lines);
    d_->guidesDirty = true;
    update();
}

const std::vector<float>& ViewportWidget::guideLines() const { return d_->guides; }

void ViewportWidget::setShowKeyLightGuide(bool show) {
    if (show == d_->keyLightGuide) return;
    d_->keyLightGuide = show;
    update();
}

bool ViewportWidget::showKeyLightGuide() const { return d_->keyLightGuide; }

void ViewportWidget::setEditedKeyLight(pyro::Vec3 towardsLight) {
    if (towardsLight == d_->editedLight) return;
    d_->editedLight = towardsLight;
    if (d_->keyLightGuide) update();
}
pyro::Vec3 ViewportWidget::keyLightGuideDirection() const { return d_->lightGuideDirection(); }
bool ViewportWidget::draggingKeyLight() const { return d_->draggingLight; }

void ViewportWidget::setShowBodies(bool show) {
    d_->bodies = show;
    update();
}

void ViewportWidget::setPointSprites(bool on) {
    d_->pointSprites = on;
    update();
}

bool ViewportWidget::pointSprites() const { return d_->pointSprites; }

void ViewportWidget::setBackgroundColor(const QColor& color) {
    d_->background = color;
    update();
}

void ViewportWidget::setRenderScale(double scale) {
    d_->autoScale = false;
    d_->renderScale = std::isnan(scale) ? 1.0 : std::clamp(scale, kMinRenderScale, 1.0);
    update();
}

double ViewportWidget::renderScale() const { return d_->renderScale; }

void ViewportWidget::setAutoRenderScale(bool on) {
    d_->autoScale = on;
    update();
}

bool ViewportWidget::autoRenderScale() const { return d_->autoScale; }

double ViewportWidget::nextAutoRenderScale(double scale, double frameMs) {
    constexpr std::size_t n = std::size(kRenderScaleLevels);
    // The level at or just below the scale in use (a hand-set scale may lie between levels).
    std::size_t level = n - 1;
    for (std::size_t i = 0; i < n; ++i)
        if (kRenderScaleLevels[i] <= scale + 1e-9) {
            level = i;
            break;
        }
    if (!(frameMs >= 0.0)) return kRenderScaleLevels[level];  // no measurement (NaN, or unknown)
    if (frameMs > kFrameBudgetMs) return kRenderScaleLevels[std::min(level + 1, n - 1)];
    if (level > 0) {
        const double up = kRenderScaleLevels[level - 1], now = kRenderScaleLevels[level];
        if (frameMs * (up * up) / (now * now) < 0.8 * kFrameBudgetMs) return up;
    }
    return kRenderScaleLevels[level];
}

void ViewportWidget::setCamera(const QVector3D& target, float distance, float yawDeg, float pitchDeg) {
    // Held to what the orbit, pan and zoom can reach; a value that is not a number keeps the
    // current one.
    auto finite = [](float v) { return std::isfinite(v); };
    if (finite(target.x()) && finite(target.y()) && finite(target.z())) d_->camera.target = target;
    if (!std::isnan(distance)) d_->camera.distance = std::clamp(distance, 0.02f, 5000.0f);
    if (finite(yawDeg)) d_->camera.yawDeg = std::fmod(yawDeg, 360.0f);
    if (!std::isnan(pitchDeg)) d_->camera.pitchDeg = std::clamp(pitchDeg, -89.0f, 89.0f);
    d_->cameraMoved();
}

QVector3D ViewportWidget::cameraTarget() const { return d_->camera.target; }
float ViewportWidget::cameraDistance() const { return d_->camera.distance; }
float ViewportWidget::cameraYaw() const { return d_->camera.yawDeg; }
float ViewportWidget::cameraPitch() const { return d_->camera.pitchDeg; }
ViewportWidget::CameraAxes ViewportWidget::cameraAxes() const {
    return {d_->camera.right(), d_->camera.up(), d_->camera.forward()};
}

QPointF ViewportWidget::project(const pyro::Vec3& world, const QSize& imageSize) const {
    const QMatrix4x4 vp =
        d_->camera.projection(float(imageSize.width()) / float(std::max(1, imageSize.height()))) * d_->camera.view();
    const QVector4D c = vp * QVector4D(world.x, world.y, world.z, 1.0f);
    // Behind the eye, or nearer than the near plane, where the renderer clips the sprites.
    if (!(c.w() > 0.0f) || c.z() < -c.w()) return QPointF(std::nan(""), std::nan(""));
    const float x = c.x() / c.w(), y = c.y() / c.w();
    return QPointF((x * 0.5 + 0.5) * imageSize.width(), (0.5 - y * 0.5) * imageSize.height());
}

void ViewportWidget::frameScene() {
    pyro::Box box;
    if (d_->snapshot) {
        for (const auto& p : d_->snapshot->tracerPosition)
            if (pyro::isFinite(p)) box.include(p);
        for (const auto& p : d_->snapshot->vortonPosition)
            if (pyro::isFinite(p)) box.include(p);
        for (const auto& b : d_->snapshot->bodies) {
            pyro::Box bb;
            bb.include(b.position);
            bb.inflate(b.radius);
            box.include(bb);
        }
    }
    if (box.empty()) {
        box.include(pyro::Vec3{-0.5f, 0.0f, -0.5f});
        box.include(pyro::Vec3{0.5f, 1.2f, 0.5f});
    }
    d_->camera.frame(box);
    d_->cameraMoved();
}

ViewportWidget::RenderStats ViewportWidget::stats() const { return d_->stats; }

bool ViewportWidget::preparationIdle() const {
    return !d_->preparer->busy() && !(d_->requestPending && d_->snapshot &&
                                      (!d_->uploaded || d_->uploaded->snapshot != d_->snapshot));
}

bool ViewportWidget::preparing() const { return d_->preparer->busy(); }

void ViewportWidget::initializeGL() {
    if (!d_->initGL()) qWarning("pyrograph viewport: %s", qPrintable(d_->glError));
    // The context can be recreated (e.g. the widget is re-parented): drop GL state with it.
    if (d_->watchedContext != context()) {
        d_->watchedContext = context();
        connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
            makeCurrent();
            d_->destroyGL();
            doneCurrent();
        });
    }
}

void ViewportWidget::resizeGL(int, int) {}

void ViewportWidget::paintGL() {
    const auto t0 = Clock::now();
    if (d_->glReady) {
        if (auto p = d_->preparer->take()) {
            d_->uploaded = std::move(p);
            d_->upload(*d_->uploaded);
            d_->requestPending = false;
        }
        // Read the previous frame's GL timer without waiting for it.
        const int prev = d_->timerIndex ^ 1;
        if (d_->timerIssued[prev]) {
            GLint available = 0;
            d_->glGetQueryObjectiv(d_->timerQuery[prev], GL_QUERY_RESULT_AVAILABLE, &available);
            if (available) {
                GLuint64 ns = 0;
                d_->glGetQueryObjectui64v(d_->timerQuery[prev], GL_QUERY_RESULT, &ns);
                d_->stats.gpuMs = double(ns) * 1e-6;
                d_->timerIssued[prev] = false;
                d_->gpuMsScale = d_->timerScale[prev];
            }
        }
        const bool timing = !d_->timerIssued[d_->timerIndex];
        if (timing) {
            d_->glBeginQuery(GL_TIME_ELAPSED, d_->timerQuery[d_->timerIndex]);
            d_->timerScale[d_->timerIndex] = d_->renderScale;
        }
        const qreal dpr = devicePixelRatioF();
        const QSize out(std::max(1, int(width() * dpr)), std::max(1, int(height() * dpr)));
        const QSize px(std::max(1, int(std::lround(out.width() * d_->renderScale))),
                       std::max(1, int(std::lround(out.height() * d_->renderScale))));
        d_->paintingWidget = true;
        d_->drawScene(px, out, false, d_->widgetTarget);
        d_->paintingWidget = false;
        d_->stats.renderSize = px;
        if (timing) {
            d_->glEndQuery(GL_TIME_ELAPSED);
            d_->timerIssued[d_->timerIndex] = true;
            d_->timerIndex ^= 1;
        }
    }
    d_->stats.cpuMs = msSince(t0);
    if (d_->autoScale && d_->glReady) {
        // The GL time is an earlier frame's (read without waiting), so it counts only when that
        // frame was drawn at this scale; under a software rasteriser paintGL's own time holds the
        // drawing.
        const double gl = d_->gpuMsScale == d_->renderScale ? d_->stats.gpuMs : 0.0;
        const double next = nextAutoRenderScale(d_->renderScale, std::max(d_->stats.cpuMs, gl));
        if (next != d_->renderScale) {
            d_->renderScale = next;
            update();
        }
    }
    const auto now = Clock::now();
    if (d_->lastPaint != Clock::time_point{}) {
        const double dt = std::chrono::duration<double>(now - d_->lastPaint).count();
        if (dt > 0.0) d_->stats.fps = d_->stats.fps > 0.0 ? 0.9 * d_->stats.fps + 0.1 / dt : 1.0 / dt;
    }
    d_->lastPaint = now;
    if (d_->overlay || d_->glFailed || (d_->flipbookFrame && !d_->glFailed)) {
        QPainter p(this);
        p.setRenderHint(QPainter::TextAntialiasing);
        if (d_->flipbookFrame && !d_->glFailed) d_->drawFlipbookFrame(p, size());
        if (d_->overlay || d_->glFailed) d_->drawOverlay(p);
    }
    Q_EMIT statsUpdated();
}

QRectF ViewportWidget::flipbookFrame(const QSize& widget) {
    // A cell is square and drawn with the camera's vertical field of view: the square of the
    // widget's height about its centre.
    const double h = widget.height();
    return {0.5 * (widget.width() - h), 0.0, h, h};
}

void ViewportWidget::setShowFlipbookFrame(bool show) {
    if (show == d_->flipbookFrame) return;
    d_->flipbookFrame = show;
    update();
}

bool ViewportWidget::showFlipbookFrame() const { return d_->flipbookFrame; }

QImage ViewportWidget::renderImage(const QSize& size, bool transparentBackground) {
    if (size.isEmpty() || size.width() > 16384 || size.height() > 16384) return {};
    if (!context()) {
        // Not shown yet: QOpenGLWidget creates its context on first show; without a window there
        // is nothing to render with.
        qWarning("pyrograph viewport: renderImage needs the widget to have been shown once");
        return {};
    }
    makeCurrent();
    if (!d_->glReady) {
        doneCurrent();
        return {};
    }
    // Prepare synchronously so the image is exactly the current snapshot seen from the camera now.
    auto prepared = prepareFrame(d_->snapshot, d_->viewKey(), d_->options());
    d_->uploaded = prepared;
    d_->upload(*prepared);
    QOpenGLFramebufferObjectFormat fmt;
    fmt.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    fmt.setInternalTextureFormat(GL_RGBA8);
    QImage image;
    {
        QOpenGLFramebufferObject fbo(size, fmt);
        if (fbo.isValid() && fbo.bind()) {
            d_->drawScene(size, size, transparentBackground, d_->imageTarget);
            image = fbo.toImage(true);
            fbo.release();
        }
    }
    doneCurrent();
    update();
    return image;
}

void ViewportWidget::mousePressEvent(QMouseEvent* e) {
    d_->lastMouse = e->position();
    setFocus();
    endKeyLightDrag();  // one whose release never came
    if (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ControlModifier)) {
        d_->dragLight = d_->lightGuideDirection();  // before the drag is under way: its start
        d_->draggingLight = true;
        Q_EMIT keyLightDragStarted();
        update();
    }
    e->accept();
}

// Left drag orbits (with Shift: pans; with Ctrl: turns the key light), middle drag pans, right
// drag zooms.
void ViewportWidget::mouseMoveEvent(QMouseEvent* e) {
    const QPointF pos = e->position();
    const QPointF delta = pos - d_->lastMouse;
    d_->lastMouse = pos;
    const Qt::MouseButtons b = e->buttons();
    if (d_->draggingLight) {
        if (!(b & Qt::LeftButton)) {
            endKeyLightDrag();  // its release went elsewhere (seen here only with mouse tracking on)
            return;
        }
        if (delta.isNull()) return;
        // 0.4° a pixel, as the orbit. The camera orbits right-handed about +y under a drag to the
        // left (orbit_camera.cpp), so the scene turns right-handed under a drag to the right, and
        // the light turns with it.
        d_->dragLight = turnKeyLight(d_->dragLight, 0.4f * float(delta.x()), -0.4f * float(delta.y()));
        Q_EMIT keyLightDragged(QVector3D(d_->dragLight.x, d_->dragLight.y, d_->dragLight.z));
        update();
        e->accept();
        return;
    }
    if ((b & Qt::MiddleButton) || ((b & Qt::LeftButton) && (e->modifiers() & Qt::ShiftModifier))) {
        d_->camera.pan(float(delta.x()), float(delta.y()), float(height()));
    } else if (b & Qt::LeftButton) {
        d_->camera.orbit(float(delta.x()), float(delta.y()));
    } else if (b & Qt::RightButton) {
        d_->camera.zoom(float(-delta.y()) / 40.0f);
    } else {
        return;
    }
    d_->cameraMoved();
    e->accept();
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton) endKeyLightDrag();
    e->accept();
}

void ViewportWidget::endKeyLightDrag() {
    if (!d_->draggingLight) return;
    d_->draggingLight = false;
    Q_EMIT keyLightDragFinished();
    update();
}

void ViewportWidget::focusOutEvent(QFocusEvent* e) {
    endKeyLightDrag();
    QOpenGLWidget::focusOutEvent(e);
}

void ViewportWidget::mouseDoubleClickEvent(QMouseEvent* e) {
    frameScene();
    e->accept();
}

void ViewportWidget::wheelEvent(QWheelEvent* e) {
    d_->camera.zoom(float(e->angleDelta().y()) / 120.0f);
    d_->cameraMoved();
    e->accept();
}

void ViewportWidget::keyPressEvent(QKeyEvent* e) {
    switch (e->key()) {
        case Qt::Key_F: frameScene(); break;
        case Qt::Key_Left: d_->camera.orbit(-20, 0); d_->cameraMoved(); break;
        case Qt::Key_Right: d_->camera.orbit(20, 0); d_->cameraMoved(); break;
        case Qt::Key_Up: d_->camera.orbit(0, 20); d_->cameraMoved(); break;
        case Qt::Key_Down: d_->camera.orbit(0, -20); d_->cameraMoved(); break;
        case Qt::Key_Plus: case Qt::Key_Equal: d_->camera.zoom(1); d_->cameraMoved(); break;
        case Qt::Key_Minus: d_->camera.zoom(-1); d_->cameraMoved(); break;
        default: QOpenGLWidget::keyPressEvent(e); return;
    }
    e->accept();
}

}  // namespace pyro::app
