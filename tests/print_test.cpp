// The print stage: orientation, packing, 3MF, the slicer's estimates, and
// `run_print` on small output folders made here (no out/ needed).
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>

#include "sherd/base/errors.h"
#include "sherd/mesh/measure.h"
#include "sherd/mesh/read_mesh.h"
#include "sherd/print/orient.h"
#include "sherd/print/pack.h"
#include "sherd/print/print_plan.h"
#include "sherd/print/slicer.h"
#include "sherd/print/write_3mf.h"
#include "sherd/render/process.h"
#include "temp_dir.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

// A closed solid from its vertices and planar faces (fans), all turned
// outward when they were given inward.
TriMesh polyhedron(std::vector<Vec3> v, const std::vector<std::vector<std::uint32_t>>& faces) {
  TriMesh m;
  m.vertices = std::move(v);
  for (const auto& f : faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) m.triangles.push_back({f[0], f[k], f[k + 1]});
  if (signed_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

TriMesh box(double x, double y, double z, Vec3 at = {}) {
  return polyhedron(
      {at + Vec3{0, 0, 0}, at + Vec3{x, 0, 0}, at + Vec3{x, y, 0}, at + Vec3{0, y, 0},
       at + Vec3{0, 0, z}, at + Vec3{x, 0, z}, at + Vec3{x, y, z}, at + Vec3{0, y, z}},
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
}

// A square pyramid standing on its apex: as modelled every side overhangs.
TriMesh inverted_pyramid(double base, double height) {
  const double h = base / 2;
  return polyhedron({{-h, -h, height}, {h, -h, height}, {h, h, height}, {-h, h, height}, {0, 0, 0}},
                    {{0, 1, 2, 3}, {1, 0, 4}, {2, 1, 4}, {3, 2, 4}, {0, 3, 4}});
}

// A wedge (triangular prism) lying on its sloped face: an overhang as modelled.
TriMesh wedge(double len, double w, double h) {
  TriMesh m = polyhedron({{0, 0, 0}, {len, 0, 0}, {0, 0, h}, {0, w, 0}, {len, w, 0}, {0, w, h}},
                         {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {0, 3, 5, 2}, {1, 2, 5, 4}});
  // Upside down: the long sloped face now faces down.
  for (Vec3& v : m.vertices) v = {v.x, -v.y, -v.z};
  return m;
}

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vec3 a = normalized(Vec3{g(rng), g(rng), g(rng)});
  Mat3 r = rotation_down(a);
  std::uniform_real_distribution<double> u(0, 2 * std::numbers::pi);
  return rotation_z(u(rng)) * r;
}

TriMesh transformed(TriMesh m, const Mat3& r) {
  for (Vec3& v : m.vertices) v = r * v;
  return m;
}

TEST(PrintOrient, RotationDownTakesEveryDirectionToMinusZ) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    Vec3 d = normalized(Vec3{g(rng), g(rng), g(rng)});
    if (i == 0) d = {0, 0, 1};
    if (i == 1) d = {0, 0, -1};
    Vec3 r = rotation_down(d) * d;
    EXPECT_NEAR(r.z, -1, 1e-9);
    Mat3 m = rotation_down(d);
    Mat3 id = m * transpose(m);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(id.m[a][b], a == b ? 1 : 0, 1e-9);
  }
}

TEST(PrintOrient, InvertedPyramidIsStoodOnItsBase) {
  TriMesh m = inverted_pyramid(60, 20);  // sides 56° from vertical
  OrientOptions opt;
  Orientation o = choose_orientation(m, {}, {}, opt);
  EXPECT_GT(o.as_modelled.area, 1000);
  EXPECT_NEAR(o.overhang.area, 0, 1e-6);
  EXPECT_NEAR(o.overhang.contact, 60 * 60, 1e-6);
}

// Invariant: whatever way a part comes in, the chosen orientation needs no
// more support than the part as modelled, and the same support for every
// rotation of the same shape.
TEST(PrintOrient, OrientedOverhangNeverExceedsModelledOverInRandomRotations) {
  std::mt19937 rng(11);
  const TriMesh shapes[] = {wedge(60, 20, 25), inverted_pyramid(30, 50), box(50, 10, 30)};
  OrientOptions opt;
  for (const TriMesh& shape : shapes) {
    const double reference = choose_orientation(shape, {}, {}, opt).overhang.area;
    for (int i = 0; i < 20; ++i) {
      TriMesh m = transformed(shape, random_rotation(rng));
      Orientation o = choose_orientation(m, {}, {}, opt);
      EXPECT_LE(o.overhang.area, o.as_modelled.area + 1e-6);
      EXPECT_NEAR(o.overhang.area, reference, 1e-6 + 1e-3 * reference);
      // measure_overhang agrees with what choose_orientation reports.
      EXPECT_NEAR(measure_overhang(m, o.rotation, {}, opt).area, o.overhang.area, 1e-9);
    }
  }
}

TEST(PrintOrient, WedgeOnItsSlopeGetsLessOverhang) {
  TriMesh m = wedge(60, 20, 25);
  OrientOptions opt;
  Orientation o = choose_orientation(m, {}, {}, opt);
  EXPECT_GT(o.as_modelled.area, 0.5 * 60 * 20);
  EXPECT_LT(o.overhang.area, 0.1 * o.as_modelled.area);
}

TEST(PrintOrient, OuterFaceKeptOffSupportsWhenItCostsLittle) {
  // A slab whose top (z = 5) is the painted face, and a small overhang
  // either way: the painted face must not end up over supports.
  TriMesh m = box(40, 30, 5);
  std::vector<bool> outer(m.triangles.size(), false);
  outer[2] = outer[3] = true;  // face {4, 5, 6, 7}
  OrientOptions opt;
  Orientation o = choose_orientation(m, outer, {}, opt);
  EXPECT_NEAR(o.overhang.outer_area, 0, 1e-9);
  EXPECT_NEAR(o.overhang.area, 0, 1e-9);
}

TEST(PrintOrient, MisfitRulesOutOrientationsTooTallForTheBed) {
  TriMesh m = box(10, 10, 100);  // stands upright as modelled, 100 mm tall
  OrientOptions opt;
  Misfit misfit = [&](const Mat3& r) {
    double z0 = 1e300, z1 = -1e300;
    for (const Vec3& v : m.vertices) z0 = std::min(z0, (r * v).z), z1 = std::max(z1, (r * v).z);
    return (z1 - z0) / 50.0;
  };
  Orientation o = choose_orientation(m, {}, {}, opt, misfit);
  EXPECT_NEAR(o.overhang.height, 10, 1e-6);
  Misfit never = [](const Mat3&) { return 2.0; };
  EXPECT_THROW(choose_orientation(m, {}, {}, opt, never), GeometryError);
}

TEST(PrintPack, MinAreaFootprintOfATurnedRectangle) {
  TriMesh m = transformed(box(80, 20, 5), rotation_z(0.5));
  Footprint f = min_area_footprint(m.vertices);
  EXPECT_NEAR(f.width, 80, 1e-6);
  EXPECT_NEAR(f.depth, 20, 1e-6);
}

TEST(PrintPack, EveryPartOnExactlyOnePlateWithinTheBedAndApart) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> size(10, 120);
  std::vector<PackItem> items;
  for (int i = 0; i < 40; ++i) items.push_back({fmt::format("p{}", i), size(rng), size(rng), 20});
  for (auto& it : items)
    if (it.depth > it.width) std::swap(it.width, it.depth);
  Bed bed;
  const double margin = 5;
  std::vector<Placement> w = shelf_pack(items, bed, margin);
  ASSERT_EQ(w.size(), items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double wi = w[i].turned ? items[i].depth : items[i].width;
    const double di = w[i].turned ? items[i].width : items[i].depth;
    EXPECT_GE(w[i].x, margin - 1e-9);
    EXPECT_GE(w[i].y, margin - 1e-9);
    EXPECT_LE(w[i].x + wi, bed.x - margin + 1e-9);
    EXPECT_LE(w[i].y + di, bed.y - margin + 1e-9);
    for (std::size_t j = 0; j < i; ++j) {
      if (w[i].plate != w[j].plate) continue;
      const double wj = w[j].turned ? items[j].depth : items[j].width;
      const double dj = w[j].turned ? items[j].width : items[j].depth;
      const bool apart =
          w[i].x + wi + margin <= w[j].x + 1e-9 || w[j].x + wj + margin <= w[i].x + 1e-9 ||
          w[i].y + di + margin <= w[j].y + 1e-9 || w[j].y + dj + margin <= w[i].y + 1e-9;
      EXPECT_TRUE(apart) << items[i].name << " overlaps " << items[j].name;
    }
  }
}

TEST(PrintPack, PartLargerThanTheBedIsNamed) {
  std::vector<PackItem> items = {{"piece_01", 50, 40, 20}, {"piece_02", 300, 40, 20}};
  try {
    shelf_pack(items, Bed{}, 5);
    FAIL() << "no error";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("piece_02 is 300 × 40 × 20 mm"));
    EXPECT_THAT(e.what(), HasSubstr("print.bed"));
  }
}

TEST(PrintSlicer, ParsesPrusaSlicerComments) {
  EXPECT_DOUBLE_EQ(parse_duration("1d 2h 3m 4s"), 86400 + 7200 + 180 + 4);
  EXPECT_DOUBLE_EQ(parse_duration("17m 4s"), 1024);
  EXPECT_LT(parse_duration("soon"), 0);
  GcodeEstimate e = parse_gcode(
      ";LAYER_CHANGE\n;Z:0.2\n; printing object piece_02 id:1 copy 0\n;TYPE:Support material\n"
      "; stop printing object piece_02 id:1 copy 0\n;LAYER_CHANGE\n;Z:0.4\n"
      "; filament used [mm] = 4300.25\n; filament used [cm3] = 10.34\n; filament used [g] = 12.83\n"
      "; estimated printing time (normal mode) = 1h 0m 10s\n; layer_height = 0.2\n");
  EXPECT_TRUE(e.missing.empty());
  EXPECT_DOUBLE_EQ(e.height, 0.4);
  EXPECT_DOUBLE_EQ(e.seconds, 3610);
  EXPECT_DOUBLE_EQ(e.filament_g, 12.83);
  EXPECT_TRUE(e.supports);
  EXPECT_EQ(e.objects_with_supports, std::set<std::string>{"piece_02"});
  EXPECT_FALSE(parse_gcode("; nothing\n").missing.empty());
}

// A minimal output folder: manifest.json and the STLs of `parts` (pieces).
fs::path make_output(const std::string& name,
                     const std::vector<std::pair<std::string, TriMesh>>& parts,
                     const std::vector<std::pair<std::string, TriMesh>>& core = {}) {
  fs::path out = test::fresh_dir("print-" + name);
  fs::create_directories(out / "stl");
  json m = {{"puzzle", name},
            {"pieces", json::array()},
            {"core", json::array()},
            {"core_magnet_holes", {{"count", 2 * static_cast<int>(parts.size())}}}};
  for (const auto& [n, mesh] : parts) {
    write_stl(mesh, out / "stl" / (n + ".stl"));
    m["pieces"].push_back(
        {{"name", n}, {"print", true}, {"stl", "stl/" + n + ".stl"}, {"magnets", {{"found", 2}}}});
  }
  for (const auto& [n, mesh] : core) {
    write_stl(mesh, out / "stl" / (n + ".stl"));
    m["core"].push_back({{"name", n}, {"stl", "stl/" + n + ".stl"}});
  }
  std::ofstream(out / "manifest.json") << m.dump(2);
  return out;
}

json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void quiet(const std::string&) {}

TEST(PrintPlan, PartTooBigForTheBedIsRefusedByName) {
  fs::path out =
      make_output("too_big", {{"piece_01", box(20, 20, 20)}, {"piece_02", box(300, 260, 240)}});
  PrintOptions opt;
  opt.slice = false;
  try {
    run_print(out, opt, quiet);
    FAIL() << "no error";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("piece_02 (stl/piece_02.stl, 300 × 260 × 240 mm) does not fit "
                                    "the bed 250 × 210 × 210 mm"));
  }
}

TEST(PrintPlan, PlatesHoldEveryPartOnceAndThe3mfHasThem) {
  std::vector<std::pair<std::string, TriMesh>> parts;
  for (int i = 1; i <= 9; ++i) parts.push_back({"piece_0" + std::to_string(i), wedge(90, 60, 40)});
  fs::path out = make_output("plates", parts, {{"core_section_1", box(120, 100, 60)}});
  PrintOptions opt;
  opt.slice = false;
  PrintSummary s = run_print(out, opt, quiet);
  json j = read_json_file(out / "print" / "print.json");
  EXPECT_EQ(s.parts, 10);
  std::map<std::string, int> seen;
  for (const json& p : j["plates"]) {
    EXPECT_TRUE(fs::exists(out / p["3mf"].get<std::string>()));
    for (const json& n : p["parts"]) ++seen[n.get<std::string>()];
    // The core lies on plates of its own, at the core's layer height.
    const bool core = p["group"] == "core";
    EXPECT_DOUBLE_EQ(p["layer_height_mm"].get<double>(), core ? 0.4 : 0.2);
  }
  EXPECT_EQ(seen.size(), 10u);
  for (const auto& [n, count] : seen) EXPECT_EQ(count, 1) << n;
  EXPECT_GE(j["plates"].size(), 3u);  // nine 90 × 60 wedges do not fit one 250 × 210 bed
  for (const json& p : j["parts"])
    EXPECT_LE(p["overhang_mm2"].get<double>(), p["overhang_as_modelled_mm2"].get<double>() + 1e-6);
  EXPECT_EQ(j["bill"]["magnets"]["count"].get<int>(), 9 * 2 + 18);
}

TEST(PrintPlan, RejectedPlateIsNamedWithItsParts) {
  fs::path out = make_output("rejected", {{"piece_01", box(20, 20, 20)}});
  PrintOptions opt;
  opt.slicer = std::string(SHERD_TEST_DATA) + "/fake-prusa-slicer";
  try {
    run_print(out, opt, quiet);
    FAIL() << "no error";
  } catch (const EngineError& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr(
            "plate_1 (piece_01): the slicer rejected it (exit code 1): Objects could not fit"));
  }
  json j = read_json_file(out / "print" / "print.json");  // the report is written all the same
  EXPECT_FALSE(j["ok"].get<bool>());
}

// The real slicer on a small plate: a 20 mm cube and a wedge that needs supports as modelled.
TEST(PrintPlan, SlicesASmallPlateWithPrusaSlicer) {
  if (!find_on_path("prusa-slicer"))
    GTEST_SKIP() << "prusa-slicer is not installed (scripts/bootstrap.sh installs it)";
  fs::path out =
      make_output("slice", {{"piece_01", box(20, 20, 20)}, {"piece_02", wedge(40, 15, 20)}});
  PrintOptions opt;
  PrintSummary s = run_print(out, opt, quiet);
  json j = read_json_file(out / "print" / "print.json");
  ASSERT_EQ(j["plates"].size(), 1u);
  const json& p = j["plates"][0];
  EXPECT_TRUE(fs::exists(out / "print" / "plate_1.gcode"));
  EXPECT_TRUE(fs::exists(out / "print" / "print.html"));
  EXPECT_GT(p["seconds"].get<double>(), 60);
  EXPECT_GT(p["filament_g"].get<double>(), 1);
  EXPECT_LT(p["filament_g"].get<double>(), 50);
  EXPECT_DOUBLE_EQ(j["totals"]["filament_g"].get<double>(), p["filament_g"].get<double>());
  EXPECT_DOUBLE_EQ(s.seconds, p["seconds"].get<double>());
  EXPECT_FALSE(p["supports"].get<bool>());  // both lie flat: the wedge on its big face
  EXPECT_THAT(j["slicer"]["version"].get<std::string>(), HasSubstr("PrusaSlicer-2."));
}

}  // namespace
}  // namespace sherd
