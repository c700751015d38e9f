#pragma once
// What the OpenGL at hand is, asked once at start: a software rasteriser (Mesa's
// llvmpipe on a machine without a GPU) draws 4x multisampling at about a third of the
// speed of none (at 58k vertices, 165 against 54 ms a frame on 2 cores), so there the
// view goes without it unless the user asks (View > Antialiasing, read at start).

#include <QString>

namespace posemls::ui {

enum class Antialiasing { Automatic, On, Off };

/// The GL_RENDERER string of a context made for the purpose; empty if none can be made.
/// Needs a QGuiApplication.
QString probeGlRenderer();
/// True for Mesa's and others' software rasterisers (llvmpipe, softpipe, swrast).
bool isSoftwareRenderer(const QString& renderer);
/// The samples a setting gives on `renderer`: Automatic is none on a software rasteriser.
int antialiasingSamples(Antialiasing setting, const QString& renderer);

/// The setting remembered by View > Antialiasing (QSettings), and storing it.
Antialiasing rememberedAntialiasing();
void rememberAntialiasing(Antialiasing setting);

/// At start, before any window: probes the renderer once and applies what depends on it:
/// the remembered antialiasing setting to MeshRenderer and the default surface format, and
/// the automatic display proxy's size (DisplayProxy::setSoftwareRenderer). Returns the
/// samples chosen.
int applyRendererChoicesAtStart();

}  // namespace posemls::ui
