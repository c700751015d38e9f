#include "viewport/gl_capabilities.h"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSettings>
#include <QSurfaceFormat>

#include "document/display_proxy.h"
#include "viewport/mesh_renderer.h"

namespace posemls::ui {

namespace {
constexpr const char* kSettingKey = "view/antialiasing";
constexpr int kSamples = 4;
}  // namespace

QString probeGlRenderer() {
  QOpenGLContext context;
  context.setFormat(MeshRenderer::surfaceFormat());
  if (!context.create()) return {};
  QOffscreenSurface surface;
  surface.setFormat(context.format());
  surface.create();
  if (!surface.isValid() || !context.makeCurrent(&surface)) return {};
  const auto* name = reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
  QString renderer = name ? QString::fromLatin1(name) : QString();
  context.doneCurrent();
  return renderer;
}

bool isSoftwareRenderer(const QString& renderer) {
  for (const char* name : {"llvmpipe", "softpipe", "swrast", "Software Rasterizer"})
    if (renderer.contains(QLatin1String(name), Qt::CaseInsensitive)) return true;
  return false;
}

int antialiasingSamples(Antialiasing setting, const QString& renderer) {
  switch (setting) {
    case Antialiasing::On: return kSamples;
    case Antialiasing::Off: return 0;
    case Antialiasing::Automatic: break;
  }
  return isSoftwareRenderer(renderer) ? 0 : kSamples;
}

Antialiasing rememberedAntialiasing() {
  const QString value = QSettings().value(kSettingKey).toString();
  if (value == QLatin1String("on")) return Antialiasing::On;
  if (value == QLatin1String("off")) return Antialiasing::Off;
  return Antialiasing::Automatic;
}

void rememberAntialiasing(Antialiasing setting) {
  const char* value = setting == Antialiasing::On ? "on" : setting == Antialiasing::Off ? "off" : "automatic";
  QSettings().setValue(kSettingKey, QString::fromLatin1(value));
}

int applyRendererChoicesAtStart() {
  const QString renderer = probeGlRenderer();
  const int samples = antialiasingSamples(rememberedAntialiasing(), renderer);
  MeshRenderer::setSamples(samples);
  QSurfaceFormat::setDefaultFormat(MeshRenderer::surfaceFormat());
  DisplayProxy::setSoftwareRenderer(isSoftwareRenderer(renderer));  // drawing dominates a drag there: a smaller proxy
  return samples;
}

}  // namespace posemls::ui
