// The renderer: what lands on which pixel (centre, corners, z-buffer order),
// the colour map's ends, skipped particles, thread-count independence, and
// the PNG file read back with libpng.

#include <gtest/gtest.h>
#include <omp.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <vector>

#include "core/io/atomic_file.hpp"
#include "core/render/colour_map.hpp"
#include "core/render/png_writer.hpp"
#include "core/render/renderer.hpp"
#include "systems.hpp"

namespace molten::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Particles of unit mass and specific heat, so temperature equals psi.
struct Scene {
  ParticleStore store;
  Box box;

  void add(const Vec3& position, double temperature) {
    ParticleInit p;
    p.position = position;
    p.psi = temperature;
    store.add(p);
  }
  [[nodiscard]] FrameView frame() const { return {store, box}; }
};

// A small picture looking along +y at the origin from 10 units away.
RenderSettings small_view() {
  RenderSettings s;
  s.width = 96;
  s.height = 64;
  s.camera = Camera{{0.0, -10.0, 0.0}, Vec3::Zero(), Vec3::UnitZ(), 30.0};
  s.t_min = 0.0;
  s.t_max = 1.0;
  s.colour_bar = false;
  return s;
}

// Ambient light only: every pixel inside a sphere is exactly its map colour.
RenderSettings flat(RenderSettings s) {
  s.lighting.ambient = 1.0;
  s.lighting.diffuse = 0.0;
  s.lighting.specular = 0.0;
  return s;
}

// The pixel column where a point at camera coordinates (x, depth) lands in small_view().
int column_of(const RenderSettings& s, double x, double depth) {
  const double focal = 0.5 * s.height / std::tan(0.5 * s.camera->fov_degrees * std::numbers::pi / 180.0);
  return static_cast<int>(std::floor(0.5 * s.width + x / depth * focal));
}

// The map position whose colour has the pixel's chromaticity: lighting scales
// a colour (the highlight aside), so this recovers the temperature it was drawn with.
double map_position(Rgb c) {
  const auto chroma = [](Rgb k) {
    const double sum = k.r + k.g + k.b;
    return std::array<double, 3>{k.r / sum, k.g / sum, k.b / sum};
  };
  const auto target = chroma(c);
  double best_u = 0.0, best = kInf;
  for (int k = 0; k <= 1000; ++k) {
    const double u = k / 1000.0;
    const auto q = chroma(colour_map(u));
    const double d = std::hypot(q[0] - target[0], q[1] - target[1], q[2] - target[2]);
    if (d < best) best = d, best_u = u;
  }
  return best_u;
}

TEST(ColourMap, EndsOrderAndClamping) {
  EXPECT_EQ(colour_map(0.0), kTemperatureStops.front().colour);
  EXPECT_EQ(colour_map(1.0), kTemperatureStops.back().colour);
  EXPECT_EQ(colour_map(-3.0), colour_map(0.0));
  EXPECT_EQ(colour_map(7.0), colour_map(1.0));
  EXPECT_EQ(colour_map(kNaN), kNonFiniteColour);
  // Brighter with temperature everywhere along the map.
  double last = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const Rgb c = colour_map(k / 100.0);
    const double luminance = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(luminance, last) << "at u = " << k / 100.0;
    last = luminance;
  }
  EXPECT_DOUBLE_EQ(colour_position(5.0, 0.0, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(colour_position(5.0, 3.0, 3.0), 0.5);
}

TEST(Render, HotParticleAtCentreBackgroundInCorner) {
  Scene scene;
  scene.add(Vec3::Zero(), 1.0);
  const RenderSettings s = small_view();
  const Image image = render(scene.frame(), s);
  ASSERT_EQ(image.width, 96);
  ASSERT_EQ(image.height, 64);
  ASSERT_EQ(image.rgb.size(), 96u * 64u * 3u);
  const Rgb centre = image.pixel(48, 32);
  EXPECT_GT(map_position(centre), 0.95);
  EXPECT_GT(centre.r, 150);
  EXPECT_EQ(image.pixel(0, 0), s.background);
  EXPECT_EQ(image.pixel(95, 63), s.background);
  EXPECT_EQ(render(scene.frame(), flat(s)).pixel(48, 32), colour_map(1.0));
}

TEST(Render, NearerParticleHidesFartherOneInEitherOrder) {
  const RenderSettings s = flat(small_view());
  for (bool near_first : {true, false}) {
    SCOPED_TRACE(near_first);
    Scene scene;
    if (near_first) scene.add({0.0, -3.0, 0.0}, 0.0);
    scene.add({0.0, 3.0, 0.0}, 1.0);
    if (!near_first) scene.add({0.0, -3.0, 0.0}, 0.0);
    EXPECT_EQ(render(scene.frame(), s).pixel(48, 32), colour_map(0.0));
  }
  // Spheres that overlap in depth: the surface nearer the camera wins per pixel.
  Scene overlap;
  overlap.add({0.0, 0.3, 0.0}, 1.0);
  overlap.add({0.0, 0.0, 0.0}, 0.0);
  EXPECT_EQ(render(overlap.frame(), s).pixel(48, 32), colour_map(0.0));
}

TEST(Render, ColdAndHotParticlesGetTheMapEnds) {
  Scene scene;
  scene.add({-1.5, 0.0, 0.0}, 3.0);
  scene.add({1.5, 0.0, 0.0}, 7.0);
  RenderSettings s = small_view();
  s.t_max = s.t_min;  // the frame's own range, [3, 7]
  const int cold = column_of(s, -1.5, 10.0), hot = column_of(s, 1.5, 10.0);
  const Image lit = render(scene.frame(), s);
  EXPECT_LT(map_position(lit.pixel(cold, 32)), 0.05);
  EXPECT_GT(map_position(lit.pixel(hot, 32)), 0.95);
  const Image plain = render(scene.frame(), flat(s));
  EXPECT_EQ(plain.pixel(cold, 32), colour_map(0.0));
  EXPECT_EQ(plain.pixel(hot, 32), colour_map(1.0));
  EXPECT_EQ(plain.pixel(48, 32), s.background);
  const TemperatureRange range = temperature_range(scene.frame(), s);
  EXPECT_EQ(range.min, 3.0);
  EXPECT_EQ(range.max, 7.0);
}

TEST(Render, SkipsNonFiniteBehindAndOffscreenParticles) {
  const RenderSettings s = small_view();
  Scene only;
  only.add(Vec3::Zero(), 0.5);
  Scene crowd;
  crowd.add({kNaN, 0.0, 0.0}, 1.0);
  crowd.add(Vec3::Zero(), 0.5);
  crowd.add({0.0, kInf, 0.0}, 1.0);
  crowd.add({0.0, -20.0, 0.0}, 1.0);  // behind the camera
  crowd.add({0.0, -10.0, 0.0}, 1.0);  // at the camera
  crowd.add({0.0, -9.8, 0.0}, 1.0);   // reaching back past it
  crowd.add({100.0, 0.0, 0.0}, 1.0);  // far outside the picture
  crowd.add({1e300, -1e300, 1e300}, 1.0);
  crowd.add({1e300, 1e300, 1e300}, 1.0);  // overflows the projection
  EXPECT_EQ(render(crowd.frame(), s).rgb, render(only.frame(), s).rgb);

  // The frame's own range and the default camera ignore particles without a position.
  RenderSettings automatic = s;
  automatic.camera.reset();
  automatic.t_max = automatic.t_min;
  Scene broken;
  broken.add({kNaN, 0.0, 0.0}, 100.0);
  broken.add(Vec3::Zero(), 1.0);
  broken.add({2.0, 0.0, 0.0}, 2.0);
  const TemperatureRange range = temperature_range(broken.frame(), automatic);
  EXPECT_EQ(range.min, 1.0);
  EXPECT_EQ(range.max, 2.0);
  const Image image = render(broken.frame(), automatic);
  EXPECT_NE(image.rgb, render(Scene{}.frame(), automatic).rgb);

  // A particle without a finite temperature is drawn in the neutral colour.
  Scene nameless;
  nameless.add(Vec3::Zero(), kNaN);
  EXPECT_EQ(render(nameless.frame(), flat(s)).pixel(48, 32), kNonFiniteColour);
  // An empty frame is all background.
  const Scene empty;
  const Image blank = render(empty.frame(), s);
  for (int y = 0; y < blank.height; ++y)
    for (int x = 0; x < blank.width; ++x) ASSERT_EQ(blank.pixel(x, y), s.background);
}

TEST(Render, DefaultCameraFitsTheWholeBlock) {
  testing::System block = testing::fcc_system(6, false);
  const FrameView frame{block.store, block.box};
  RenderSettings s;
  s.width = 240;
  s.height = 135;
  s.colour_bar = false;
  const Image image = render(frame, s);
  std::size_t covered = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool border = x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1;
      if (border) {
        ASSERT_EQ(image.pixel(x, y), s.background) << x << ", " << y;
      }
      covered += image.pixel(x, y) != s.background;
    }
  }
  // Fits, yet fills a good part of the picture.
  EXPECT_GT(covered, image.rgb.size() / 3 / 5);
}

TEST(Render, ColourBarRunsFromColdAtTheBottomToHotAtTheTop) {
  Scene scene;
  RenderSettings s = flat(small_view());
  s.width = 480;
  s.height = 270;
  s.colour_bar = true;
  const Image image = render(scene.frame(), s);
  const int x = s.width - 10 - 7 / 2 - 1;  // the bar's middle column: margin 10, width 7
  EXPECT_EQ(image.pixel(x, s.height * 17 / 20 - 1), colour_map(0.0));
  EXPECT_EQ(image.pixel(x, s.height * 3 / 20), colour_map(1.0));
}

TEST(Render, SameImageAtAnyThreadCount) {
  testing::System block = testing::fcc_system(6, false, 1.0, 0.2);
  const FrameView frame{block.store, block.box};
  RenderSettings s;
  s.width = 320;
  s.height = 180;
  omp_set_num_threads(1);
  const Image one = render(frame, s);
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    EXPECT_EQ(render(frame, s).rgb, one.rgb) << threads << " threads";
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST(Render, RejectsSettingsThatDefineNoPicture) {
  Scene scene;
  scene.add(Vec3::Zero(), 1.0);
  RenderSettings s = small_view();
  s.width = 0;
  EXPECT_THROW(render(scene.frame(), s), std::invalid_argument);
  s = small_view();
  s.camera->up = Vec3::UnitY();  // along the view direction
  EXPECT_THROW(render(scene.frame(), s), std::invalid_argument);
  s = small_view();
  s.camera->look_at = s.camera->position;
  EXPECT_THROW(render(scene.frame(), s), std::invalid_argument);
  s = small_view();
  s.particle_radius = kNaN;
  EXPECT_THROW(render(scene.frame(), s), std::invalid_argument);
}

// Reads an 8-bit RGB PNG with libpng's simplified API.
Image read_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return {};
  png.format = PNG_FORMAT_RGB;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) return {};
  return image;
}

TEST(PngWriter, FileHoldsTheImage) {
  Scene scene;
  scene.add({-1.0, 0.0, 0.0}, 0.2);
  scene.add({1.0, 0.0, 0.5}, 0.9);
  RenderSettings s = small_view();
  s.width = 123;  // odd sizes catch row-stride mistakes
  s.height = 45;
  const Image image = render(scene.frame(), s);
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "molten_test_render.png";
  write_png(path, image);

  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 8> signature{};
  in.read(reinterpret_cast<char*>(signature.data()), signature.size());
  const std::array<unsigned char, 8> expected{137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
  EXPECT_EQ(signature, expected);

  const Image back = read_png(path);
  EXPECT_EQ(back.width, 123);
  EXPECT_EQ(back.height, 45);
  EXPECT_EQ(back.rgb, image.rgb);
  std::filesystem::remove(path);
}

TEST(PngWriter, RejectsBadImagesAndMissingFolders) {
  Image image(4, 3);
  EXPECT_THROW(write_png(std::filesystem::path(::testing::TempDir()) / "molten_missing" / "x.png", image),
               io::FileError);
  image.rgb.pop_back();
  EXPECT_THROW(write_png(std::filesystem::path(::testing::TempDir()) / "molten_bad.png", image),
               std::invalid_argument);
  EXPECT_THROW(write_png(std::filesystem::path(::testing::TempDir()) / "molten_empty.png", Image{}),
               std::invalid_argument);
}

// The sample picture to look at: an FCC block (4000 particles) hot at one
// corner and cold at the opposite one, at the default size and camera.
TEST(Render, SampleOfAHeatedBlock) {
  testing::System block = testing::fcc_system(10, false);
  const Vec3 lo = block.box.lo(), span = block.box.lengths();
  for (std::size_t i = 0; i < block.store.size(); ++i) {
    const Vec3 u = (block.store.position(i) - lo).cwiseQuotient(span);
    block.store.psi[i] = 4.0 * (u[0] + u[1] + u[2]) / 3.0;
  }
  const Image image = render(FrameView{block.store, block.box}, RenderSettings{});
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "molten_render_check.png";
  write_png(path, image);
  EXPECT_EQ(read_png(path).rgb, image.rgb);
}

}  // namespace
}  // namespace molten::render
