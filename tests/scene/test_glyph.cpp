// Extruded glyphs: closed, outward-wound prisms of the font's cells (divergence-theorem volume,
// paired directed edges, exact area), read correctly from the wall, and their config keys.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "ellipsis/scene/glyph_font.h"
#include "ellipsis/scene/glyph.h"
#include "ellipsis/scene/scene.h"
#include "scene/config_test_util.h"

namespace ellipsis {
namespace {

int filled_cells(char c) {
  int n = 0;
  for (int row = 0; row < kGlyphRows; ++row)
    for (int col = 0; col < kGlyphCols; ++col) n += glyph_cell(c, col, row);
  return n;
}

TEST(Glyph, EveryCharacterIsAClosedOutwardPrismOfItsCells) {
  const double w = 0.25, h = 0.35, d = 0.04, cw = w / kGlyphCols, ch = h / kGlyphRows;
  ASSERT_EQ(glyph_characters().size(), 36u);
  for (char c : glyph_characters()) {
    const TriangleMesh m = make_glyph(c, w, h, d);
    const int cells = filled_cells(c);
    ASSERT_GT(cells, 4) << c;
    // Divergence theorem: sum over triangles of x . (n dA) / 3 is the enclosed volume when
    // the surface is closed and wound outwards.
    double volume = 0, area = 0;
    // Closed and consistently oriented: every directed edge a -> b has a partner b -> a.
    std::map<std::tuple<long, long, long, long, long, long>, int> edges;
    auto key = [](const Vec3& p) {
      return std::tuple<long, long, long>(std::lround(p.x() * 1e9), std::lround(p.y() * 1e9),
                                          std::lround(p.z() * 1e9));
    };
    for (const auto& f : m.faces) {
      const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &q = m.vertices[f[2]];
      volume += a.dot(b.cross(q)) / 6.0;
      area += 0.5 * (b - a).cross(q - a).norm();
      for (int e = 0; e < 3; ++e) {
        const auto [x0, y0, z0] = key(m.vertices[f[e]]);
        const auto [x1, y1, z1] = key(m.vertices[f[(e + 1) % 3]]);
        ++edges[{x0, y0, z0, x1, y1, z1}];
      }
    }
    EXPECT_NEAR(volume, cells * cw * ch * d, 1e-15) << c;
    // Area: front and back squares of every cell, plus a side wherever a 4-neighbour is empty.
    int vertical_sides = 0, horizontal_sides = 0;
    for (int row = 0; row < kGlyphRows; ++row)
      for (int col = 0; col < kGlyphCols; ++col) {
        if (!glyph_cell(c, col, row)) continue;
        vertical_sides += !glyph_cell(c, col - 1, row) + !glyph_cell(c, col + 1, row);
        horizontal_sides += !glyph_cell(c, col, row - 1) + !glyph_cell(c, col, row + 1);
      }
    EXPECT_NEAR(area, 2 * cells * cw * ch + vertical_sides * ch * d + horizontal_sides * cw * d,
                1e-14)
        << c;
    // Straight edges inside a face are shared between its two triangles, and sides between
    // diagonal neighbours meet along one line; each directed edge must still be paired.
    for (const auto& [e, count] : edges) {
      const auto [x0, y0, z0, x1, y1, z1] = e;
      const auto back = edges.find({x1, y1, z1, x0, y0, z0});
      ASSERT_NE(back, edges.end()) << c;
      EXPECT_EQ(back->second, count) << c;
    }
    // Bounds: exactly the requested box.
    const auto b = m.bounds();
    EXPECT_NEAR(b[1].z() - b[0].z(), d, 1e-15) << c;
    EXPECT_LE(b[1].x() - b[0].x(), w + 1e-15) << c;
    EXPECT_LE(b[1].y() - b[0].y(), h + 1e-15) << c;
  }
}

TEST(Glyph, ReadsCorrectlyFromTheWall) {
  // Seen from the wall, +x is to the left: the stem of an L (its first column) is at +x, its
  // foot (bottom row) spans to -x at the bottom only.
  const TriangleMesh m = make_glyph('L', 0.5, 0.7, 0.1);
  double sx = 0, n = 0;
  for (const Vec3& v : m.vertices) {
    sx += v.x();
    ++n;
    if (v.x() < -0.1) {
      EXPECT_LE(v.y(), -0.25 + 1e-12) << "only the foot (bottom row, y <= -0.25) reaches -x";
    }
  }
  EXPECT_GT(sx / n, 0.05);
  EXPECT_TRUE(glyph_cell('l', 0, 0));  // lower case maps to upper case
  EXPECT_FALSE(is_glyph_character('?'));
  EXPECT_THROW(make_glyph('?', 1, 1, 1), std::invalid_argument);
}

RenderConfig parse(const std::string& text) { return test::parse_config(text, {}, "glyph.yaml"); }

std::string config_error(const std::string& text) {
  return test::config_error_of(text, "glyph.yaml");
}

TEST(Glyph, ConfigKeysAndErrors) {
  const RenderConfig c =
      parse("scene: {objects: [{shape: glyph, text: S, size: [0.2, 0.3, 0.02]}]}\n");
  ASSERT_EQ(c.objects.size(), 1u);
  EXPECT_EQ(c.objects[0].shape, ShapeKind::Glyph);
  EXPECT_EQ(c.objects[0].text, "S");
  EXPECT_EQ(parse(to_yaml(c)).objects[0].text, "S");
  const Scene scene = build_scene(c);
  EXPECT_EQ(scene.triangle_count(), make_glyph('S', 0.2, 0.3, 0.02).faces.size());
  EXPECT_NE(config_error("scene: {objects: [{shape: glyph}]}\n").find("text"), std::string::npos);
  const std::string bad = config_error("scene:\n  objects:\n    - {shape: glyph, text: '#'}\n");
  EXPECT_NE(bad.find("glyph.yaml:3:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("0123456789"), std::string::npos) << bad;
  EXPECT_NE(config_error("scene: {objects: [{shape: glyph, text: AB}]}\n").find("one character"),
            std::string::npos);
  EXPECT_NE(config_error("scene: {objects: [{shape: quad, text: A}]}\n").find("only valid"),
            std::string::npos);
}

}  // namespace
}  // namespace ellipsis
