// Rig limits (rig_limits.h): a parent chain deeper than kMaxRigDepth or more than
// kMaxRigHandles handles is refused where the rig is read, in a rig file, in a project and
// when edited in the program, with a message naming the limit. A 100,000-deep chain used
// to be accepted (and crashed the GUI's Outliner); the check itself is linear.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "posemls/rig/rig_limits.h"
#include "posemls/rig/rig_ops.h"
#include "test_handles.h"
#include "test_paths.h"

namespace posemls {
namespace {

/// Point handles h0 <- h1 <- ... : handle i has i ancestors.
Rig chain(int count) {
  Rig rig;
  rig.name = "chain";
  for (int i = 0; i < count; ++i) rig.handles.push_back(test::point("h" + std::to_string(i), {float(i) * 0.01f, 0, 0}, i - 1));
  return rig;
}

std::string depthMessage(int handle) {
  return "handle " + std::to_string(handle) + " 'h" + std::to_string(handle) + "': parent chain is " + std::to_string(handle) +
         " handles deep, more than the limit of " + std::to_string(kMaxRigDepth);
}

TEST(RigLimits, ChainAtTheDepthLimitIsAccepted) { EXPECT_NO_THROW(validateRig(chain(kMaxRigDepth + 1), "rig 'chain'")); }

TEST(RigLimits, DeeperChainIsRefusedNamingTheLimit) {
  EXPECT_EQ(test::errorOf<RigError>([] { validateRig(chain(kMaxRigDepth + 2), "rig 'chain'"); }),
            "rig 'chain': " + depthMessage(kMaxRigDepth + 1));
}

TEST(RigLimits, HundredThousandDeepRigFileAndProjectAreRefused) {
  const auto dir = test::scratchDir("rig_limits");
  const Rig deep = chain(100000);
  std::ofstream(dir / "deep.json") << rigToJsonText(deep);  // rigToJsonText does not validate; saveRig would
  EXPECT_EQ(test::errorOf<RigError>([&] { loadRig(dir / "deep.json"); }),
            "rig 'deep.json': 100000 handles, more than the limit of " + std::to_string(kMaxRigHandles));
  // Within the handle limit but too deep, inside a project.
  Project project = newProject(chain(5000));
  project.mesh.builtinFigure = true;
  // Saving it is refused (what is written must open again: issue 37), the old file kept...
  std::ofstream(dir / "deep.posemls") << "old";
  EXPECT_NE(test::errorOf<ProjectError>([&] { saveProject(project, dir / "deep.posemls"); }).find("it would not open again"),
            std::string::npos);
  std::ifstream kept(dir / "deep.posemls");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "old");
  // ...and such a file made elsewhere is refused on opening.
  Project small = newProject(chain(3));
  small.mesh.builtinFigure = true;
  saveProject(small, dir / "deep.posemls");
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(dir / "deep.posemls"));
  doc["rig"] = nlohmann::json::parse(rigToJsonText(chain(5000)));
  std::ofstream(dir / "deep.posemls") << doc.dump();
  EXPECT_EQ(test::errorOf<ProjectError>([&] { loadProject(dir / "deep.posemls"); }),
            "project 'deep.posemls': rig: " + depthMessage(kMaxRigDepth + 1));
}

TEST(RigLimits, TooManyHandlesAreRefused) {
  Rig flat;
  for (int i = 0; i <= kMaxRigHandles; ++i) flat.handles.push_back(test::point("p" + std::to_string(i), {0, 0, float(i)}, -1));
  EXPECT_EQ(
      test::errorOf<RigError>([&] { validateRig(flat, "rig 'flat'"); }),
      "rig 'flat': " + std::to_string(kMaxRigHandles + 1) + " handles, more than the limit of " + std::to_string(kMaxRigHandles));
}

TEST(RigLimits, ReparentingPastTheDepthLimitIsRefused) {
  Rig rig = chain(kMaxRigDepth + 1);
  rig.handles.push_back(test::point("loose", {0, 1, 0}, -1));
  const int loose = int(rig.handles.size()) - 1;
  EXPECT_NE(test::errorOf<RigError>([&] { reparentHandle(rig, loose, kMaxRigDepth); }).find("more than the limit of"),
            std::string::npos);
  EXPECT_EQ(rig.handles[std::size_t(loose)].parent, -1);  // unchanged
  EXPECT_NO_THROW(reparentHandle(rig, loose, kMaxRigDepth - 1));
}

}  // namespace
}  // namespace posemls
