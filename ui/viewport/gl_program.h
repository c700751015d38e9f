#pragma once
// Compiling a GLSL program with errors that say what failed.

#include <QOpenGLShaderProgram>
#include <memory>

namespace posemls::ui {

/// Compiles and links `vertex`, the optional `geometry` and `fragment` (which gets
/// "#version 330 core" and shaders::kColorGlsl prepended) in the current context. Vertex
/// inputs use layout(location = N). Throws posemls::Error naming the program and stage and
/// quoting the driver's log and GL version.
std::unique_ptr<QOpenGLShaderProgram> buildGlProgram(const char* name, const char* vertex, const char* geometry,
                                                     const char* fragment);

}  // namespace posemls::ui
