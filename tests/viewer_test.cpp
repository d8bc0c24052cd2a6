// puzzle.glb and viewer.html: what a glTF reader and a browser get.
#include <assimp/scene.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "mesh_fixtures.h"
#include "sherd/base/errors.h"
#include "sherd/mesh/urn.h"
#include "sherd/viewer/viewer_html.h"
#include "sherd/viewer/write_glb.h"
#include "temp_dir.h"

namespace sherd {
namespace {

ViewerScene small_scene() {
  ViewerScene s;
  s.title = "Test <urn>";
  for (int i = 0; i < 3; ++i) {
    ViewerPart p;
    p.name = fmt::format("piece_{:02d}", i + 1);
    p.kind = "piece";
    p.number = fmt::format("{:02d}", i + 1);
    p.index = i;
    p.base = i == 0;
    p.colour = "#a0c0e0";
    p.stl = "stl/" + p.name + ".stl";
    p.mesh = test::cube({10.0 * i, 0, 100}, 5);
    if (!p.base) p.magnets = {{{10.0 * i, 0, 98}, {0, 0, 1}}};
    s.parts.push_back(p);
  }
  for (int i = 0; i < 2; ++i) {
    ViewerPart p;
    p.name = fmt::format("core_section_{}", i + 1);
    p.kind = "core_section";
    p.colour = "#cfc9bf";
    p.stl = "stl/" + p.name + ".stl";
    p.mesh = test::cube({0, 0, 20.0 * i}, 8);
    s.parts.push_back(p);
  }
  return s;
}

nlohmann::json json_chunk(const std::string& glb) {
  std::uint32_t len = 0, type = 0;
  std::memcpy(&len, glb.data() + 12, 4);
  std::memcpy(&type, glb.data() + 16, 4);
  EXPECT_EQ(type, 0x4E4F534Au);
  return nlohmann::json::parse(glb.substr(20, len));
}

const aiNode* find_node(const aiNode* n, const std::string& name) {
  if (name == n->mName.C_Str()) return n;
  for (unsigned i = 0; i < n->mNumChildren; ++i)
    if (const aiNode* f = find_node(n->mChildren[i], name)) return f;
  return nullptr;
}

TEST(ViewerGlb, AGltfReaderFindsOneNamedNodePerPart) {
  const ViewerScene scene = small_scene();
  const std::string glb = glb_bytes(scene);
  Assimp::Importer importer;
  const aiScene* read = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  ASSERT_NE(read, nullptr) << importer.GetErrorString();
  for (const ViewerPart& p : scene.parts) {
    const aiNode* n = find_node(read->mRootNode, p.name);
    ASSERT_NE(n, nullptr) << p.name;
    ASSERT_EQ(n->mNumMeshes, 1u) << p.name;
    EXPECT_EQ(read->mMeshes[n->mMeshes[0]]->mNumFaces, p.mesh.triangles.size()) << p.name;
  }
  // The core's sections hang under one node "core".
  const aiNode* core = find_node(read->mRootNode, "core");
  ASSERT_NE(core, nullptr);
  EXPECT_EQ(core->mNumChildren, 2u);
}

TEST(ViewerGlb, PartNodesCarryNumberBaseAndMagnets) {
  const ViewerScene scene = small_scene();
  const nlohmann::json doc = json_chunk(glb_bytes(scene));
  std::set<std::string> seen;
  for (const auto& node : doc.at("nodes")) {
    const std::string name = node.value("name", "");
    for (const ViewerPart& p : scene.parts) {
      if (p.name != name) continue;
      seen.insert(name);
      const auto& x = node.at("extras");
      EXPECT_EQ(x.at("kind"), p.kind);
      EXPECT_EQ(x.at("stl"), p.stl);
      if (p.kind != "piece") continue;
      EXPECT_EQ(x.at("number"), p.number);
      EXPECT_EQ(x.at("base"), p.base);
      EXPECT_EQ(x.at("magnets").size(), p.magnets.size());
    }
  }
  EXPECT_EQ(seen.size(), scene.parts.size());
  EXPECT_FALSE(doc.contains("extensionsUsed"));  // none is used
}

TEST(ViewerGlb, RootTurnsThePuzzleFrameIntoGltfsYUpMetres) {
  const ViewerScene scene = small_scene();
  const std::string glb = glb_bytes(scene);
  Assimp::Importer importer;
  const aiScene* read = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  ASSERT_NE(read, nullptr);
  const aiNode* n = find_node(read->mRootNode, "piece_01");
  ASSERT_NE(n, nullptr);
  aiMatrix4x4 world;
  for (const aiNode* a = n; a; a = a->mParent) world = a->mTransformation * world;
  // piece_01 is a cube around (0, 0, 100) mm: 10 cm above O, so at y = +0.1 m in glTF.
  const aiMesh* m = read->mMeshes[n->mMeshes[0]];
  aiVector3D c(0, 0, 0);
  for (unsigned i = 0; i < m->mNumVertices; ++i) c += world * m->mVertices[i];
  c /= static_cast<ai_real>(m->mNumVertices);
  EXPECT_NEAR(c.y, 0.1, 0.01);
  EXPECT_NEAR(c.z, 0.0, 0.01);
}

TEST(ViewerScene, SimplifyingForDisplayKeepsToTheBudget) {
  ViewerScene scene;
  for (int i = 0; i < 2; ++i) {
    ViewerPart p;
    p.name = fmt::format("piece_{:02d}", i + 1);
    p.kind = "piece";
    p.mesh = make_urn(read_urn_profile(std::filesystem::path(SHERD_SOURCE_DIR) / "examples" /
                                       "saltdean-urn" / "profile.json"),
                      20000);
    scene.parts.push_back(p);
  }
  const std::size_t before = 2 * scene.parts[0].mesh.triangles.size();
  const std::size_t kept = simplify_for_display(scene, 8000);
  EXPECT_LT(kept, before);
  EXPECT_LE(kept, 8000u * 11 / 10);
  std::size_t sum = 0;
  for (const auto& p : scene.parts) sum += p.mesh.triangles.size();
  EXPECT_EQ(sum, kept);
}

TEST(ViewerHtml, Base64IsWhatAtobReads) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(ViewerHtml, ModulesBecomeOneClassicScript) {
  ThreeSources t;
  t.version = "test";
  t.module_js = "const a=1,b=2;class C{}export{a as REVISION,C as Scene,b};";
  t.orbit_controls =
      "import {\n\tVector3\n} from 'three';\nclass OrbitControls {}\nexport { OrbitControls };\n";
  const std::string js = three_classic_script(t);
  EXPECT_EQ(js.find("export"), std::string::npos);
  EXPECT_EQ(js.find("import"), std::string::npos);
  EXPECT_NE(js.find("REVISION:a"), std::string::npos);
  EXPECT_NE(js.find("Scene:C"), std::string::npos);
  EXPECT_NE(js.find("b:b"), std::string::npos);
  EXPECT_NE(js.find("} = THREE;"), std::string::npos);
  EXPECT_NE(js.find("THREE.OrbitControls = OrbitControls;"), std::string::npos);
  t.module_js = "no exports here";
  EXPECT_THROW(three_classic_script(t), Error);
}

TEST(ViewerHtml, PageEmbedsTheGlbAndThreeAndNeedsNoNetwork) {
  const auto three = read_three(SHERD_SOURCE_DIR);
  if (!three) GTEST_SKIP() << "node_modules/three is not installed (scripts/bootstrap.sh)";
  const ViewerScene scene = small_scene();
  const std::string glb = glb_bytes(scene);
  const std::string html = viewer_html(scene, glb, *three);
  EXPECT_NE(html.find("Test &lt;urn&gt;"), std::string::npos);
  EXPECT_NE(html.find(base64(glb).substr(0, 76)), std::string::npos);
  EXPECT_NE(html.find("window.THREE="), std::string::npos);
  // Nothing to fetch: no script or style from elsewhere, no module imports.
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link rel=\"stylesheet\""), std::string::npos);
  EXPECT_EQ(html.find("type=\"module\""), std::string::npos);
}

// Sets SHERD_ROOT for one test and puts it back afterwards.
class SherdRootGuard {
 public:
  explicit SherdRootGuard(const std::string& value) {
    if (const char* p = std::getenv("SHERD_ROOT")) old_ = p;
    ::setenv("SHERD_ROOT", value.c_str(), 1);
  }
  ~SherdRootGuard() {
    if (old_)
      ::setenv("SHERD_ROOT", old_->c_str(), 1);
    else
      ::unsetenv("SHERD_ROOT");
  }

 private:
  std::optional<std::string> old_;
};

TEST(ViewerHtml, ThreeIsFoundUnderSherdRoot) {
  test::TempDir dir("three-root");
  const auto build = dir.path() / "node_modules" / "three" / "build";
  std::filesystem::create_directories(build);
  std::ofstream(build / "three.module.min.js") << "export{};";
  SherdRootGuard env(dir.path().string());
  EXPECT_EQ(find_three_root(), std::filesystem::absolute(dir.path()).lexically_normal());
}

// A SHERD_ROOT without three is passed over, as the engine's search does: the tree above the
// program (this test's build folder in the source tree) still has it.
TEST(ViewerHtml, AWrongSherdRootFallsThroughToTheProgramsTree) {
  const std::filesystem::path tree = std::filesystem::path(SHERD_SOURCE_DIR).lexically_normal();
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!read_three(tree))
    GTEST_SKIP() << "node_modules/three is not installed (scripts/bootstrap.sh)";
  if (exe.string().rfind(tree.string() + "/", 0) != 0)
    GTEST_SKIP() << "this test program is not inside the source tree " << tree;
  test::TempDir wrong("no-three");
  SherdRootGuard env(wrong.path().string());
  EXPECT_EQ(find_three_root(), tree);
}

}  // namespace
}  // namespace sherd
