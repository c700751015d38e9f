#include "viewport/gl_program.h"

#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <string>

#include "posemls/base/errors.h"
#include "viewport/mesh_shaders.h"

namespace posemls::ui {

std::unique_ptr<QOpenGLShaderProgram> buildGlProgram(const char* name, const char* vertex, const char* geometry,
                                                     const char* fragment) {
  auto program = std::make_unique<QOpenGLShaderProgram>();
  const auto fail = [&](const char* stage) {
    const auto* context = QOpenGLContext::currentContext();
    const char* version = context ? reinterpret_cast<const char*>(context->functions()->glGetString(GL_VERSION)) : nullptr;
    throw Error(std::string("OpenGL: the ") + name + " " + stage + " shader failed (PoseMLS needs OpenGL 3.3; this is " +
                (version ? version : "no context") + "): " + program->log().trimmed().toStdString());
  };
  const QByteArray fragmentSource = QByteArray("#version 330 core\n") + shaders::kColorGlsl + fragment;
  if (!program->addShaderFromSourceCode(QOpenGLShader::Vertex, vertex)) fail("vertex");
  if (geometry && !program->addShaderFromSourceCode(QOpenGLShader::Geometry, geometry)) fail("geometry");
  if (!program->addShaderFromSourceCode(QOpenGLShader::Fragment, fragmentSource)) fail("fragment");
  if (!program->link()) fail("program link of the");
  return program;
}

}  // namespace posemls::ui
