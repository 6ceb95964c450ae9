#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/colour_map.hpp"

namespace molten::render {
namespace {

// Output rows per band: enough bands to balance two to a few dozen threads,
// and a band's depth and hit buffers (1920 x 16 samples at the default size
// and supersampling, 370 kB) stay in L2.
constexpr int kBandRows = 8;
// A sample that hit no sphere.
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Sphere {
  Vec3 centre = Vec3::Zero();  // camera coordinates
  double outside = 0.0;        // |centre|^2 - r^2, positive: the camera is outside the sphere
  int x0 = 0, x1 = -1;         // sample columns and rows that may hit it, inclusive, clipped;
  int y0 = 0, y1 = -1;         // x1 < x0 marks a skipped particle
  Vec3 colour = Vec3::Zero();  // base colour, each channel in [0, 1]
};

// The picture in samples: sample column s looks along x/z = slope_x[s], row s along y/z = slope_y[s].
struct Raster {
  int width = 0, height = 0;
  double focal = 0.0;  // samples per unit of slope
  std::vector<double> slope_x, slope_y;
};

Raster make_raster(const RenderSettings& settings, const Camera& camera) {
  Raster r;
  r.width = settings.width * settings.supersample;
  r.height = settings.height * settings.supersample;
  r.focal = 0.5 * r.height / std::tan(0.5 * camera.fov_degrees * std::numbers::pi / 180.0);
  r.slope_x.resize(static_cast<std::size_t>(r.width));
  r.slope_y.resize(static_cast<std::size_t>(r.height));
  for (int s = 0; s < r.width; ++s) r.slope_x[s] = (s + 0.5 - 0.5 * r.width) / r.focal;
  for (int s = 0; s < r.height; ++s) r.slope_y[s] = (0.5 * r.height - s - 0.5) / r.focal;
  return r;
}

// The slopes a/z of the two tangents from the camera to a circle of radius r
// centred at (a, z), z > r: the exact extent of a sphere's image along one axis.
std::pair<double, double> tangent_slopes(double a, double z, double r) {
  const double root = r * std::sqrt(a * a + z * z - r * r);
  const double denom = z * z - r * r;
  return {(a * z - root) / denom, (a * z + root) / denom};
}

// Fills in the sample bounds of a sphere, or leaves it skipped when it is
// behind the camera, reaches back past it, or misses the picture.
void clip(Sphere& s, double radius, const Raster& raster) {
  const Vec3& c = s.centre;
  if (!c.allFinite() || !(c[2] > radius)) return;
  const auto [xs_lo, xs_hi] = tangent_slopes(c[0], c[2], radius);
  const auto [ys_lo, ys_hi] = tangent_slopes(c[1], c[2], radius);
  const double col_lo = xs_lo * raster.focal + 0.5 * raster.width - 0.5;
  const double col_hi = xs_hi * raster.focal + 0.5 * raster.width - 0.5;
  const double row_lo = 0.5 * raster.height - ys_hi * raster.focal - 0.5;
  const double row_hi = 0.5 * raster.height - ys_lo * raster.focal - 0.5;
  const double last_col = raster.width - 1.0, last_row = raster.height - 1.0;
  // Written so that a NaN from an overflowing coordinate also counts as a miss.
  if (!(col_hi >= 0.0 && col_lo <= last_col && row_hi >= 0.0 && row_lo <= last_row)) return;
  s.x0 = static_cast<int>(std::max(0.0, std::floor(col_lo)));
  s.x1 = static_cast<int>(std::min(last_col, std::ceil(col_hi)));
  s.y0 = static_cast<int>(std::max(0.0, std::floor(row_lo)));
  s.y1 = static_cast<int>(std::min(last_row, std::ceil(row_hi)));
}

Vec3 unit_colour(Rgb c) { return Vec3(c.r, c.g, c.b) / 255.0; }

// Lit colour of the sample that hit sphere s at depth t along ray (sx, sy, 1).
Vec3 shade(const Sphere& s, double t, double sx, double sy, const Lighting& light, const Vec3& to_light) {
  const Vec3 ray(sx, sy, 1.0);
  const Vec3 normal = (t * ray - s.centre).normalized();
  const Vec3 half = (to_light - ray.normalized()).normalized();
  const double lambert = normal.dot(to_light);
  const double highlight = lambert > 0.0 ? std::pow(std::max(0.0, normal.dot(half)), light.shininess) : 0.0;
  const Vec3 lit = s.colour * (light.ambient + light.diffuse * std::max(0.0, lambert)) +
                   Vec3::Constant(light.specular * highlight);
  return lit.cwiseMax(0.0).cwiseMin(1.0);
}

// Spheres listed per band in particle order (compressed rows: band b's spheres
// are index[start[b]] .. index[start[b + 1] - 1]).
struct BandLists {
  std::vector<std::size_t> start;
  std::vector<std::uint32_t> index;
};

BandLists bin_by_band(const std::vector<Sphere>& spheres, int band_samples, int bands) {
  BandLists lists;
  lists.start.assign(static_cast<std::size_t>(bands) + 1, 0);
  for (const Sphere& s : spheres)
    if (s.x1 >= s.x0)
      for (int b = s.y0 / band_samples; b <= s.y1 / band_samples; ++b) ++lists.start[b + 1];
  for (int b = 0; b < bands; ++b) lists.start[b + 1] += lists.start[b];
  lists.index.resize(lists.start.back());
  std::vector<std::size_t> fill(lists.start.begin(), lists.start.end() - 1);
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    if (s.x1 >= s.x0)
      for (int b = s.y0 / band_samples; b <= s.y1 / band_samples; ++b)
        lists.index[fill[b]++] = static_cast<std::uint32_t>(i);
  }
  return lists;
}

void draw_colour_bar(Image& image) {
  const int bar = std::max(6, image.width / 64);
  const int margin = std::max(6, image.width / 48);
  const int x0 = image.width - margin - bar, x1 = image.width - margin;  // [x0, x1)
  const int y0 = image.height * 3 / 20, y1 = image.height * 17 / 20;    // [y0, y1)
  if (x0 < 1 || y1 - y0 < 4) return;
  const Rgb frame{90, 90, 90};
  for (int y = y0 - 1; y <= y1; ++y) {
    const double u = static_cast<double>(y1 - 1 - y) / static_cast<double>(y1 - 1 - y0);
    for (int x = x0 - 1; x <= x1; ++x) {
      const bool edge = y < y0 || y >= y1 || x < x0 || x >= x1;
      image.set_pixel(x, y, edge ? frame : colour_map(u));
    }
  }
}

void validate(const RenderSettings& s) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("render settings: " + what);
  };
  require(s.width >= 1 && s.width <= 16384, "width must lie in [1, 16384]");
  require(s.height >= 1 && s.height <= 16384, "height must lie in [1, 16384]");
  require(s.supersample >= 1 && s.supersample <= 8, "supersample must lie in [1, 8]");
  require(std::isfinite(s.particle_radius) && s.particle_radius > 0.0, "particle_radius must be positive");
  require(s.lighting.direction.allFinite() && s.lighting.direction.norm() > 0.0,
          "lighting direction must be finite and non-zero");
}

}  // namespace

Camera default_camera(const FrameView& frame, const RenderSettings& settings) {
  ViewFit fit;
  fit.aspect = static_cast<double>(settings.width) / settings.height;
  fit.pad = settings.particle_radius;
  if (!settings.colour_bar) fit.fill_width = fit.fill_height;
  return default_camera(particle_bounds(frame.store), fit);
}

TemperatureRange temperature_range(const FrameView& frame, const RenderSettings& settings) {
  if (settings.t_max > settings.t_min) return {settings.t_min, settings.t_max};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < frame.store.size(); ++i) {
    const double t = frame.temperature(i);
    if (!std::isfinite(t) || !frame.store.position(i).allFinite()) continue;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (lo > hi) return {};
  return {lo, hi};
}

Image render(const FrameView& frame, const RenderSettings& settings) {
  validate(settings);
  const Camera camera = settings.camera ? *settings.camera : default_camera(frame, settings);
  const ViewBasis basis = view_basis(camera);
  const Raster raster = make_raster(settings, camera);
  const TemperatureRange range = temperature_range(frame, settings);
  const double radius = settings.particle_radius;

  // Project: one sphere per particle, each written by one thread.
  const std::size_t n = frame.store.size();
  if (n >= kNone) throw std::invalid_argument("render: more particles than a 32-bit index holds");
  std::vector<Sphere> spheres(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(n); ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const Vec3 p = frame.store.position(i);
    if (!p.allFinite()) continue;
    Sphere& s = spheres[i];
    s.centre = basis.to_camera(p);
    s.outside = s.centre.squaredNorm() - radius * radius;
    clip(s, radius, raster);
    s.colour = unit_colour(colour_map(colour_position(frame.temperature(i), range.min, range.max)));
  }

  const int ss = settings.supersample;
  const int band_samples = kBandRows * ss;
  const int bands = (raster.height + band_samples - 1) / band_samples;
  const BandLists lists = bin_by_band(spheres, band_samples, bands);
  const Vec3 to_light = settings.lighting.direction.normalized();
  const Vec3 background = unit_colour(settings.background);
  Image image(settings.width, settings.height);

#pragma omp parallel
  {
    const std::size_t band_size = static_cast<std::size_t>(band_samples) * static_cast<std::size_t>(raster.width);
    std::vector<double> depth(band_size);
    std::vector<std::uint32_t> hit(band_size);
#pragma omp for schedule(dynamic)
    for (int b = 0; b < bands; ++b) {
      const int row0 = b * band_samples;
      const int rows = std::min(band_samples, raster.height - row0);
      std::fill(depth.begin(), depth.end(), std::numeric_limits<double>::infinity());
      std::fill(hit.begin(), hit.end(), kNone);
      // Z-buffer: per sample 7 flops and one depth read, a sqrt and a division on
      // a hit; strict < keeps the lower particle index on an exact tie,
      // whichever thread draws the band.
      for (std::size_t e = lists.start[b]; e < lists.start[b + 1]; ++e) {
        const std::uint32_t id = lists.index[e];
        const Sphere& s = spheres[id];
        for (int row = std::max(row0, s.y0); row <= std::min(row0 + rows - 1, s.y1); ++row) {
          const double sy = raster.slope_y[row];
          const double a_row = sy * sy + 1.0;
          const double b_row = sy * s.centre[1] + s.centre[2];
          const std::size_t line = static_cast<std::size_t>(row - row0) * static_cast<std::size_t>(raster.width);
          for (int col = s.x0; col <= s.x1; ++col) {
            const double sx = raster.slope_x[col];
            const double a = sx * sx + a_row;
            const double half_b = sx * s.centre[0] + b_row;
            const double disc = half_b * half_b - a * s.outside;
            if (disc < 0.0) continue;
            const double t = (half_b - std::sqrt(disc)) / a;
            if (t < depth[line + col]) {
              depth[line + col] = t;
              hit[line + col] = id;
            }
          }
        }
      }
      // Shade each sample and average ss x ss samples into one pixel.
      for (int y = row0 / ss; y < (row0 + rows) / ss; ++y) {
        for (int x = 0; x < settings.width; ++x) {
          Vec3 sum = Vec3::Zero();
          for (int row = y * ss; row < (y + 1) * ss; ++row) {
            for (int col = x * ss; col < (x + 1) * ss; ++col) {
              const std::size_t at = static_cast<std::size_t>(row - row0) * static_cast<std::size_t>(raster.width) +
                                     static_cast<std::size_t>(col);
              sum += hit[at] == kNone ? background
                                      : shade(spheres[hit[at]], depth[at], raster.slope_x[col], raster.slope_y[row],
                                              settings.lighting, to_light);
            }
          }
          const Vec3 c = sum * (255.0 / (ss * ss));
          image.set_pixel(x, y,
                          {static_cast<std::uint8_t>(std::lround(c[0])), static_cast<std::uint8_t>(std::lround(c[1])),
                           static_cast<std::uint8_t>(std::lround(c[2]))});
        }
      }
    }
  }
  if (settings.colour_bar) draw_colour_bar(image);
  return image;
}

}  // namespace molten::render
