// The antialiasing choice at start: none on a software rasteriser unless asked, the
// setting remembered, and the renderer this test machine really has (Mesa's llvmpipe
// under Xvfb or offscreen, where the automatic choice must then be no multisampling).

#include <gtest/gtest.h>

#include <QSettings>

#include "viewport/gl_capabilities.h"
#include "viewport/mesh_renderer.h"

namespace posemls::ui {
namespace {

TEST(GlCapabilities, SoftwareRasterisersGetNoMultisamplingUnlessAsked) {
  EXPECT_TRUE(isSoftwareRenderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(isSoftwareRenderer("Software Rasterizer"));
  EXPECT_FALSE(isSoftwareRenderer("NVIDIA GeForce RTX 3060/PCIe/SSE2"));
  EXPECT_FALSE(isSoftwareRenderer("AMD Radeon Graphics (radeonsi, renoir, LLVM 15.0.6, DRM 3.49)"));
  EXPECT_EQ(antialiasingSamples(Antialiasing::Automatic, "llvmpipe (LLVM 15.0.6, 256 bits)"), 0);
  EXPECT_EQ(antialiasingSamples(Antialiasing::Automatic, "Mesa Intel(R) UHD Graphics 620 (KBL GT2)"), 4);
  EXPECT_EQ(antialiasingSamples(Antialiasing::On, "llvmpipe (LLVM 15.0.6, 256 bits)"), 4);
  EXPECT_EQ(antialiasingSamples(Antialiasing::Off, "NVIDIA GeForce RTX 3060/PCIe/SSE2"), 0);
}

TEST(GlCapabilities, TheSettingIsRememberedAndAppliedAtStart) {
  const QVariant before = QSettings().value("view/antialiasing");
  rememberAntialiasing(Antialiasing::Off);
  EXPECT_EQ(rememberedAntialiasing(), Antialiasing::Off);
  EXPECT_EQ(applyRendererChoicesAtStart(), 0);
  EXPECT_EQ(MeshRenderer::surfaceFormat().samples(), 0);
  rememberAntialiasing(Antialiasing::Automatic);
  const QString renderer = probeGlRenderer();
  ASSERT_FALSE(renderer.isEmpty()) << "no OpenGL context could be made";
  EXPECT_EQ(applyRendererChoicesAtStart(), isSoftwareRenderer(renderer) ? 0 : 4) << renderer.toStdString();
  MeshRenderer::setSamples(4);  // the other tests' pictures are made with the default
  QSurfaceFormat::setDefaultFormat(MeshRenderer::surfaceFormat());
  if (before.isValid()) QSettings().setValue("view/antialiasing", before);
  else
    QSettings().remove("view/antialiasing");
}

}  // namespace
}  // namespace posemls::ui
