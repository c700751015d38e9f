// The document: opening routes by extension, failures leave it unchanged and name the
// file, displayed positions stream with their normals.

#include <gtest/gtest.h>

#include <QSignalSpy>

#include "document/display_state.h"
#include "document/document.h"
#include "gui_test_support.h"
#include "posemls/base/errors.h"

namespace posemls::ui {
namespace {

TEST(Document, RoutesFilesByExtension) {
  EXPECT_EQ(Document::fileKind("a/b/arm.obj"), Document::FileKind::Mesh);
  EXPECT_EQ(Document::fileKind("ARM.PLY"), Document::FileKind::Mesh);
  EXPECT_EQ(Document::fileKind("arm.glb"), Document::FileKind::Mesh);
  EXPECT_EQ(Document::fileKind("arm.txt"), Document::FileKind::Unknown);
  EXPECT_EQ(Document::fileKind("arm"), Document::FileKind::Unknown);
  EXPECT_TRUE(Document::openFileFilter().contains("*.obj"));
}

TEST(Document, SetMeshSignalsAndClearsTheHistory) {
  Document document;
  QSignalSpy meshChanged(&document, &Document::meshChanged);
  QSignalSpy pathChanged(&document, &Document::filePathChanged);
  document.setMesh(test::uvSphere(8, 12), "/tmp/ball.obj", "ball.obj");
  EXPECT_EQ(meshChanged.count(), 1);
  EXPECT_EQ(pathChanged.count(), 0) << "a bare mesh is a new project without a file";
  EXPECT_EQ(document.meshPath(), "/tmp/ball.obj");
  EXPECT_TRUE(document.filePath().isEmpty());
  ASSERT_NE(document.project(), nullptr);
  EXPECT_TRUE(document.rig().handles.empty());
  EXPECT_EQ(document.project()->clips.size(), 1u);
  EXPECT_EQ(document.displayName(), "ball.obj");
  EXPECT_EQ(document.display().positions().size(), document.restMesh().vertexCount());
  EXPECT_EQ(document.display().normals().size(), document.restMesh().vertexCount());
  EXPECT_EQ(document.undoStack()->count(), 0);
  EXPECT_TRUE(document.undoStack()->isClean());
}

TEST(Document, OpenAMissingFileThrowsNamingItAndKeepsTheScene) {
  Document document;
  document.setMesh(test::uvSphere(8, 12), {}, "ball");
  const auto before = document.restMesh().vertexCount();
  QSignalSpy meshChanged(&document, &Document::meshChanged);
  try {
    document.open("/nonexistent/missing_arm.obj");
    FAIL() << "no exception";
  } catch (const MeshIoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing_arm.obj"), std::string::npos) << e.what();
  }
  EXPECT_EQ(meshChanged.count(), 0);
  EXPECT_EQ(document.restMesh().vertexCount(), before);
}

TEST(Document, OpenAnUnknownKindThrowsListingWhatItReads) {
  Document document;
  try {
    document.open("/tmp/notes.txt");
    FAIL() << "no exception";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("notes.txt"), std::string::npos) << message;
    EXPECT_NE(message.find(".obj"), std::string::npos) << message;
  }
}

TEST(Document, OpensAMeshFile) {
  const auto dir = test::scratchDir("gui_document_open");
  const QString path = test::writeTextFile(dir / "tri.obj", test::triangleObj());
  Document document;
  document.open(path);
  EXPECT_EQ(document.restMesh().vertexCount(), 3u);
  EXPECT_EQ(document.restMesh().faceCount(), 1u);
  EXPECT_EQ(document.displayName(), "tri.obj");
  EXPECT_TRUE(document.meshPath().endsWith("tri.obj"));
}

TEST(Document, DisplayedPositionsStreamWithNormals) {
  Document document;
  document.setMesh(test::uvSphere(8, 12), {}, "ball");
  QSignalSpy moved(&document.display(), &DisplayState::positionsChanged);
  std::vector<Eigen::Vector3f> shifted = document.restMesh().positions;
  for (auto& p : shifted) p.x() *= -1.0f;  // a mirror: normals must follow
  document.display().setDisplayedPositions(shifted);
  EXPECT_EQ(moved.count(), 1);
  EXPECT_EQ(document.display().positions(), shifted);
  EXPECT_TRUE(document.restMesh().positions[1].isApprox(Eigen::Vector3f(-shifted[1].x(), shifted[1].y(), shifted[1].z())))
      << "the rest mesh is untouched";
  for (std::size_t i = 0; i < shifted.size(); ++i) EXPECT_NEAR(document.display().normals()[i].norm(), 1.0f, 1e-4f);

  shifted.pop_back();
  EXPECT_THROW(document.display().setDisplayedPositions(shifted), Error);
  EXPECT_EQ(moved.count(), 1);
}

}  // namespace
}  // namespace posemls::ui
