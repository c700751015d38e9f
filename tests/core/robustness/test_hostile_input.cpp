// Large and hostile input: files that claim absurd sizes, end mid-record, disagree with
// their own headers, point outside their buffers or nest a million deep. Each must be
// rejected with a clear error, quickly, without allocating what the header claims. Each
// case runs in a forked child whose peak resident memory (VmHWM) and time are
// measured, so an allocation the size of a header's claim shows even when it would
// succeed. And a large mesh loads, precomputes its weights and deforms within the
// paper's memory (537 MB for 3,000,000 points x 5 handles, METHOD.md "Cost structure").

#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/mls/deformer.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_handles.h"
#include "test_meshes.h"
#include "test_paths.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define POSEMLS_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define POSEMLS_TEST_SANITIZED 1
#endif
#endif
#ifndef POSEMLS_TEST_SANITIZED
#define POSEMLS_TEST_SANITIZED 0
#endif

namespace posemls {
namespace {

namespace fs = std::filesystem;

/// Sanitizers shadow and quarantine memory (RSS means little there) and run slower.
constexpr bool kSanitized = POSEMLS_TEST_SANITIZED;
/// CPU seconds a rejection may cost: the child's own work, which the other core's load
/// does not change (a wall clock on a shared 2-core machine does).
constexpr double kCpuSecondsLimit = kSanitized ? 20.0 : 2.0;
constexpr long kMemoryLimitKb = 64 * 1024;  ///< what a rejected small file may cost

/// The process's peak resident memory (VmHWM), in KB.
long peakRssKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

/// Starts a fresh measurement: memory the parent freed goes back to the system (else the
/// child would reuse it without growing), and the high-water mark restarts at the
/// current size (/proc/self/clear_refs, Linux 4.0).
void resetPeakRss() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

struct ChildOutcome {
  enum Kind { Loaded, Rejected, OtherException, Crashed } kind = Crashed;
  std::string message;      ///< the error's message, or how the child died
  double seconds = 0.0;     ///< wall time spent in `work` (reported, not tested)
  double cpuSeconds = 0.0;  ///< CPU time of `work` (user + system)
  long bytesRead = 0;       ///< bytes `work` read from files (/proc/self/io rchar)
  long peakGrowthKb = 0;    ///< growth of peak resident memory (VmHWM) during `work`
};

/// Bytes this process has read through read() and friends so far (Linux's rchar).
long bytesReadSoFar() {
  std::ifstream io("/proc/self/io");
  std::string key;
  long value = 0;
  while (io >> key >> value)
    if (key == "rchar:") return value;
  return 0;
}

double cpuSecondsSoFar() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

/// Runs `work` in a forked child: whether it returned, threw posemls::Error or something
/// else (or died), how long it took and how much its peak resident memory grew. `work`
/// must not use OpenMP (loaders do not): a forked child of a process whose OpenMP pool
/// exists waits for it forever.
ChildOutcome runInChild(const std::function<void()>& work) {
  int pipeFds[2];
  if (pipe(pipeFds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(pipeFds[0]);
    resetPeakRss();
    const long before = peakRssKb();
    const auto start = std::chrono::steady_clock::now();
    const double cpuStart = cpuSecondsSoFar();
    const long readStart = bytesReadSoFar();
    int kind = ChildOutcome::Loaded;
    std::string message;
    try {
      work();
    } catch (const Error& e) {
      kind = ChildOutcome::Rejected;
      message = e.what();
    } catch (const std::exception& e) {
      kind = ChildOutcome::OtherException;
      message = e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu = cpuSecondsSoFar() - cpuStart;
    const long read = bytesReadSoFar() - readStart;
    std::ostringstream out;
    out << kind << "\n" << seconds << "\n" << cpu << "\n" << read << "\n" << (peakRssKb() - before) << "\n" << message;
    const std::string text = out.str();
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = write(pipeFds[1], text.data() + written, text.size() - written);
      if (n <= 0) break;
      written += std::size_t(n);
    }
    close(pipeFds[1]);
    std::fflush(stdout);
    _exit(0);
  }
  close(pipeFds[1]);
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = read(pipeFds[0], buffer, sizeof buffer)) > 0) text.append(buffer, std::size_t(n));
  close(pipeFds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ChildOutcome outcome;
  if (!WIFEXITED(status) || text.empty()) {
    outcome.message = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status)) : "no report";
    return outcome;
  }
  std::istringstream in(text);
  int kind = 0;
  in >> kind >> outcome.seconds >> outcome.cpuSeconds >> outcome.bytesRead >> outcome.peakGrowthKb;
  in.ignore(1);
  std::getline(in, outcome.message, '\0');
  outcome.kind = ChildOutcome::Kind(kind);
  return outcome;
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string le32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string f32(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

/// Writes `bytes` as `name` and expects `load` to reject it with every one of `parts` in
/// the message, without a large allocation, reading no more than a few times the file and
/// within a CPU-time limit.
void expectRejected(const std::string& folderName, const std::string& name, const std::string& bytes,
                    const std::function<void(const fs::path&)>& load, const std::vector<std::string>& parts) {
  const fs::path folder = test::scratchDir("hostile_" + folderName);
  const fs::path file = folder / name;
  writeBytes(file, bytes);
  const ChildOutcome outcome = runInChild([&] { load(file); });
  SCOPED_TRACE(name);
  ASSERT_EQ(outcome.kind, ChildOutcome::Rejected) << "not rejected with posemls::Error: " << outcome.message;
  for (const std::string& part : parts)
    EXPECT_NE(outcome.message.find(part), std::string::npos) << "message: " << outcome.message << "\nmissing: " << part;
  EXPECT_NE(outcome.message.find(name), std::string::npos) << "the message does not name the file: " << outcome.message;
  EXPECT_LE(outcome.bytesRead, 4 * long(bytes.size()) + (1 << 20)) << "read past what the file holds";
  EXPECT_LT(outcome.cpuSeconds, kCpuSecondsLimit);
  if (!kSanitized) {
    EXPECT_LT(outcome.peakGrowthKb, kMemoryLimitKb) << outcome.message;
  }
  std::printf("  %-28s %7.3f s cpu %9ld B read %7ld KB  %s\n", name.c_str(), outcome.cpuSeconds, outcome.bytesRead,
              outcome.peakGrowthKb, outcome.message.c_str());
}

void expectMeshRejected(const std::string& folderName, const std::string& name, const std::string& bytes,
                        const std::vector<std::string>& parts) {
  expectRejected(
      folderName, name, bytes, [](const fs::path& p) { (void)loadMesh(p); }, parts);
}

const std::string kXyz = "property float x\nproperty float y\nproperty float z\n";
const std::string kFaceList = "property list uchar int vertex_indices\n";

// ---- headers that claim 10^12 elements --------------------------------------------------

TEST(HostileInput, HeadersClaimingATrillionElements) {
  expectMeshRejected("claims", "trillion_ascii.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + kXyz + "end_header\n0 0 0\n",
                     {"element 'vertex' count 1000000000000 is too large"});
  expectMeshRejected("claims", "trillion_faces.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + kXyz + "element face 1000000000000\n" +
                         kFaceList + "end_header\n",
                     {"element 'face' count 1000000000000 is too large"});
  // Within the count's range but far beyond the file: refused before reading a record.
  expectMeshRejected(
      "claims", "billions_binary.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n" + kXyz + "end_header\n" + std::string(24, '\0'),
      {"truncated", "4000000000 vertices", "24 bytes remain"});
  expectMeshRejected("claims", "billions_ascii.ply",
                     "ply\nformat ascii 1.0\nelement vertex 4000000000\n" + kXyz + "end_header\n0 0 0\n1 0 0\n",
                     {"truncated", "4000000000 vertices", "ends after 2"});
  expectMeshRejected("claims", "trillion.off", "OFF\n1000000000000 1 0\n0 0 0\n",
                     {"line 2", "vertex count 1000000000000 is too large"});
  expectMeshRejected("claims", "trillion_faces.off", "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n",
                     {"face count 1000000000000 is too large"});
  expectMeshRejected("claims", "billions.off", "OFF\n2000000000 1 0\n0 0 0\n",
                     {"truncated", "2000000000 vertices", "the file has 1"});
  // Binary STL's count is 32 bits: the largest, over one triangle's worth of bytes.
  const std::string triangle = std::string(12, '\0') + f32(0) + f32(0) + f32(0) + f32(1) + f32(0) + f32(0) + f32(0) + f32(1) +
                               f32(0) + std::string(2, '\0');
  expectMeshRejected("claims", "max_count.stl", std::string(80, ' ') + le32(0xFFFFFFFFu) + triangle,
                     {"binary STL", "4294967295 triangles", "134 bytes"});
  // Many binary STL headers start with "solid": still read as a binary file that is cut.
  expectMeshRejected("claims", "solid_header.stl", "solid exported" + std::string(66, ' ') + le32(1000000u) + triangle,
                     {"binary STL", "1000000 triangles", "134 bytes"});
}

// ---- files that end mid-record ----------------------------------------------------------

TEST(HostileInput, FilesEndingMidRecord) {
  expectMeshRejected("cut", "cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1", {"truncated", "line 3"});
  expectMeshRejected("cut", "cut_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", {"truncated", "line 4"});
  expectMeshRejected("cut", "cut_ascii.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + kXyz + "end_header\n0 0 0\n1 0 0\n0 1",
                     {"truncated", "vertex 2"});
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + kXyz + "element face 1\n" + kFaceList + "end_header\n";
  for (int k = 0; k < 9; ++k) binary += f32(float(k % 2));
  binary += std::string(1, '\3') + le32(0) + le32(1);  // the third index is missing
  expectMeshRejected("cut", "cut_binary.ply", binary, {"truncated", "1 face (at least 13 bytes), 9 bytes remain"});
  expectMeshRejected("cut", "cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1", {"truncated", "ends inside face 0"});
  expectMeshRejected("cut", "cut_vertex.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1", {"truncated", "vertex 2"});
  expectMeshRejected("cut", "cut_ascii.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
                     {"truncated", "facet 0"});
  const std::string header = std::string(80, ' ') + le32(2);
  expectMeshRejected("cut", "cut_binary.stl", header + std::string(70, '\0'), {"binary STL", "2 triangles", "154 bytes"});
  // A GLB cut inside its JSON chunk.
  const std::string json = R"({"asset":{"version":"2.0"},"meshes":[]})";
  const std::string glb = le32(0x46546C67) + le32(2) + le32(12 + 8 + std::uint32_t(json.size())) +
                          le32(std::uint32_t(json.size())) + le32(0x4E4F534A) + json;
  expectMeshRejected("cut", "cut.glb", glb.substr(0, glb.size() - 10), {"not a valid GLB file"});
}

// ---- binary PLY whose sizes disagree with its header ------------------------------------

TEST(HostileInput, BinaryPlyWithWrongSizes) {
  const auto ply = [](const std::string& vertexType, int vertices, int faces, const std::string& data) {
    std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) + "\n";
    for (const char* axis : {"x", "y", "z"}) text += "property " + vertexType + " " + axis + "\n";
    text += "element face " + std::to_string(faces) + "\n" + kFaceList + "end_header\n";
    return text + data;
  };
  std::string floats;
  for (int k = 0; k < 9; ++k) floats += f32(float(k == 3 || k == 7));
  const std::string face = std::string(1, '\3') + le32(0) + le32(1) + le32(2);
  expectMeshRejected("sizes", "float_data_double_header.ply", ply("double", 3, 1, floats + face),
                     {"truncated", "3 vertices", "at least 72 bytes", "49 bytes remain"});
  expectMeshRejected("sizes", "more_faces_than_data.ply", ply("float", 3, 4, floats + face),
                     {"truncated", "4 faces", "13 bytes remain"});
  expectMeshRejected("sizes", "long_list.ply", ply("float", 3, 1, floats + std::string(1, '\xff') + le32(0) + le32(1) + le32(2)),
                     {"truncated", "face 0"});
  expectMeshRejected("sizes", "index_past_vertices.ply",
                     ply("float", 3, 1, floats + std::string(1, '\3') + le32(0) + le32(1) + le32(7)),
                     {"face 0", "vertex index 7 is out of range", "3 vertices"});
  expectMeshRejected("sizes", "negative_index.ply",
                     ply("float", 3, 1, floats + std::string(1, '\3') + le32(0) + le32(1) + le32(0xFFFFFFFFu)),
                     {"face 0", "vertex index -1 is out of range"});
}

// ---- glTF whose accessors point outside their buffers -----------------------------------

/// A one-triangle glTF with an embedded buffer (positions, then three uint16 indices);
/// `edit` changes the document's text before it is written.
std::string gltfText(const std::string& accessors, const std::string& views, std::size_t byteLength = 44) {
  const std::string base64 =  // 9 floats (0 0 0, 1 0 0, 0 1 0), then indices 0 1 2 and 2 bytes of padding
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
  return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "scene": 0, "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": )" +
         std::to_string(byteLength) + R"(, "uri": "data:application/octet-stream;base64,)" + base64 + R"("}],
    "bufferViews": )" +
         views + R"(, "accessors": )" + accessors + "}";
}

const std::string kViews =
    R"([{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}])";
std::string accessorsWith(const std::string& positionCount, const std::string& positionOffset = "0") {
  return R"([{"bufferView": 0, "byteOffset": )" + positionOffset + R"(, "componentType": 5126, "count": )" + positionCount +
         R"(, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])";
}

TEST(HostileInput, GltfAccessorsOutsideTheirBuffers) {
  // The document itself is well formed: it loads as it is.
  {
    const fs::path folder = test::scratchDir("hostile_gltf_ok");
    writeBytes(folder / "ok.gltf", gltfText(accessorsWith("3"), kViews));
    EXPECT_EQ(loadMesh(folder / "ok.gltf").vertexCount(), 3u);
  }
  expectMeshRejected("gltf", "count_past_view.gltf", gltfText(accessorsWith("1000"), kViews),
                     {"POSITION (accessor 0)", "1000 elements reach past the end of bufferView 0"});
  expectMeshRejected("gltf", "trillion_count.gltf", gltfText(accessorsWith("1000000000000"), kViews),
                     {"POSITION (accessor 0)", "1000000000000 elements reach past the end of bufferView 0"});
  expectMeshRejected("gltf", "offset_past_view.gltf", gltfText(accessorsWith("3", "30"), kViews),
                     {"POSITION (accessor 0)", "reach past the end of bufferView 0"});
  expectMeshRejected("gltf", "huge_offset.gltf", gltfText(accessorsWith("3", "9223372036854775807"), kViews),
                     {"reach past the end of bufferView 0"});
  expectMeshRejected(
      "gltf", "view_past_buffer.gltf",
      gltfText(accessorsWith("3"),
               R"([{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 40, "byteLength": 6}])"),
      {"indices (accessor 1)", "bufferView 1 reaches past the end of its buffer"});
  expectMeshRejected(
      "gltf", "view_wraps.gltf",
      gltfText(
          accessorsWith("3"),
          R"([{"buffer": 0, "byteOffset": 18446744073709551600, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}])"),
      {"POSITION (accessor 0): bufferView 0 reaches past the end of its buffer"});
  expectMeshRejected(
      "gltf", "no_such_view.gltf",
      gltfText(
          R"([{"bufferView": 7, "componentType": 5126, "count": 3, "type": "VEC3"}, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])",
          kViews),
      {"POSITION (accessor 0): no valid bufferView"});
  // A buffer claiming a terabyte over 44 bytes of data: tinygltf compares before it allocates.
  expectMeshRejected("gltf", "terabyte_buffer.gltf", gltfText(accessorsWith("3"), kViews, 1000000000000),
                     {"not a valid glTF file"});
  // The same in a GLB: its BIN chunk is 44 bytes.
  std::string json = gltfText(accessorsWith("3"), kViews, 1000000000000);
  const auto uri = json.find(R"(, "uri")");
  json.erase(uri, json.find('}', uri) - uri);
  while (json.size() % 4) json += ' ';
  std::string bin = std::string(36, '\0') + std::string(8, '\0');
  const std::string glb = le32(0x46546C67) + le32(2) + le32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size())) +
                          le32(std::uint32_t(json.size())) + le32(0x4E4F534A) + json + le32(std::uint32_t(bin.size())) +
                          le32(0x004E4942) + bin;
  expectMeshRejected("gltf", "terabyte_buffer.glb", glb, {"not a valid GLB file"});
  // A GLB whose header claims more bytes than the file has.
  std::string longer = glb;
  const std::uint32_t claimed = 0x7FFFFFFFu;
  std::memcpy(longer.data() + 8, &claimed, 4);
  expectMeshRejected("gltf", "claims_2gb.glb", longer, {"not a valid GLB file"});
}

// ---- JSON nested a million deep ---------------------------------------------------------

TEST(HostileInput, JsonNestedAMillionDeep) {
  const std::string deepArray = std::string(1000000, '[') + std::string(1000000, ']');
  std::string deepObject;
  for (int i = 0; i < 1000000; ++i) deepObject += "{\"a\":";
  deepObject += "0" + std::string(1000000, '}');
  const Rig rig = rigFromJsonText(
      R"({"format": "posemls-rig", "version": 1, "handles": [{"name": "root", "type": "point", "position": [0, 0, 0], "radius": 0.1}]})",
      "r");
  expectRejected("json", "deep_rig.json", deepArray, [](const fs::path& p) { (void)loadRig(p); },
                 {"rig 'deep_rig.json'", "JSON nested more than 64 levels deep"});
  expectRejected("json", "deep_object_rig.json", "{\"format\": \"posemls-rig\", \"x\": " + deepObject + "}",
                 [](const fs::path& p) { (void)loadRig(p); }, {"nested more than 64 levels deep"});
  expectRejected("json", "deep_pose.json", deepArray, [&](const fs::path& p) { (void)loadPose(p, rig); },
                 {"pose 'deep_pose.json'", "nested more than 64 levels deep"});
  expectRejected("json", "deep_project.posemls", "{\"format\": \"posemls-project\", \"rig\": " + deepArray + "}",
                 [](const fs::path& p) { (void)loadProject(p); },
                 {"project 'deep_project.posemls'", "nested more than 64 levels deep"});
  expectRejected("json", "deep_object.posemls", deepObject, [](const fs::path& p) { (void)loadProject(p); },
                 {"nested more than 64 levels deep"});
  // glTF's JSON goes through tinygltf, which has no depth limit of its own.
  // tinygltf recursed through it and overflowed the stack (found by this test); the
  // loader now refuses glTF JSON deeper than 512 levels before tinygltf sees it.
  expectMeshRejected("json", "deep.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + deepArray + "}",
                     {"JSON nested more than 512 levels deep"});
  const std::string json = "{\"asset\": {\"version\": \"2.0\"}, \"extensions\": {\"x\": " + deepArray + "}} ";
  const std::string glb = le32(0x46546C67) + le32(2) + le32(std::uint32_t(20 + json.size())) + le32(std::uint32_t(json.size())) +
                          le32(0x4E4F534A) + json;
  expectMeshRejected("json", "deep.glb", glb, {"JSON nested more than 512 levels deep"});
}

// ---- a large mesh: load, weights, deform within the memory goal --------------------------

/// Loads a `side` x `side` grid written as binary PLY, builds a deformer with five handles
/// (three bones, two points), deforms one pose, and returns the peak RSS growth. In this
/// process, not a forked child: the deformer uses OpenMP, whose thread pool a child of a
/// process that already ran parallel code would wait for forever.
ChildOutcome largeMeshRun(int side, const fs::path& folder) {
  const fs::path file = folder / "grid.ply";
  {
    const Mesh grid = test::gridMesh(side, side, [](float s, float t) { return Eigen::Vector3f(s, t, 0.1f * s * t); });
    saveMesh(grid, file);
  }
  ChildOutcome outcome;
  resetPeakRss();
  const long before = peakRssKb();
  const auto start = std::chrono::steady_clock::now();
  try {
    const Mesh mesh = loadMesh(file);
    Rig rig;
    rig.handles = {test::bone("a", {0.1f, 0.1f, 0}, {0.5f, 0.1f, 0}, -1), test::bone("b", {0.5f, 0.1f, 0}, {0.9f, 0.5f, 0}, 0),
                   test::bone("c", {0.5f, 0.5f, 0}, {0.5f, 0.9f, 0}, 0), test::point("d", {0.9f, 0.9f, 0}, 2),
                   test::point("e", {0.1f, 0.9f, 0}, 0)};
    Deformer deformer(mesh, rig.deformationHandles());
    Pose pose = Pose::rest(rig.handles.size());
    pose.locals[1].rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ()));
    std::vector<Eigen::Vector3f> out(mesh.vertexCount());
    deformer.deform(poseRig(rig, pose), out);
    for (const auto& p : out)
      if (!p.allFinite()) throw std::runtime_error("non-finite output");
    std::printf("  %zu vertices x 5 handles: deformer state %.1f MB\n", mesh.vertexCount(), double(deformer.stateBytes()) / 1e6);
    outcome.kind = ChildOutcome::Loaded;
  } catch (const std::exception& e) {
    outcome.kind = ChildOutcome::OtherException;
    outcome.message = e.what();
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.peakGrowthKb = peakRssKb() - before;
  return outcome;
}

/// The paper's memory for 3,000,000 x 5 (METHOD.md), per vertex: 537 MB / 3,000,000.
constexpr double kGoalBytesPerVertex = 537e6 / 3e6;

void expectWithinMemoryGoal(int side) {
  const fs::path folder = test::scratchDir("hostile_large_" + std::to_string(side));
  const ChildOutcome outcome = largeMeshRun(side, folder);
  ASSERT_EQ(outcome.kind, ChildOutcome::Loaded) << outcome.message;
  const double vertices = double(side) * side;
  const double bytesPerVertex = double(outcome.peakGrowthKb) * 1024.0 / vertices;
  std::printf(
      "  %.0f vertices: load + weights + deform in %.2f s, peak RSS growth %.1f MB = %.0f bytes per vertex "
      "(goal %.0f, the paper's 537 MB at 3,000,000 x 5)\n",
      vertices, outcome.seconds, double(outcome.peakGrowthKb) / 1024.0, bytesPerVertex, kGoalBytesPerVertex);
  if (!kSanitized) {
    EXPECT_LT(bytesPerVertex, kGoalBytesPerVertex);
  }
  fs::remove_all(folder);
}

TEST(LargeInput, MeshLoadsPrecomputesAndDeformsWithinTheMemoryGoal) {
  expectWithinMemoryGoal(kSanitized ? 200 : 550);  // 302,500 vertices (40,000 under sanitizers)
}

/// The 3,000,000-vertex case (about 2 s and 500 MB): POSEMLS_LARGE_TESTS=1.
TEST(LargeInput, ThreeMillionVerticesWithinTheMemoryGoal) {
  if (!std::getenv("POSEMLS_LARGE_TESTS")) GTEST_SKIP() << "set POSEMLS_LARGE_TESTS=1 for the 3,000,000-vertex case";
  expectWithinMemoryGoal(1733);  // 3,003,289 vertices
}

}  // namespace
}  // namespace posemls
