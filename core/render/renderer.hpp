#pragma once
// The engine's own renderer: each particle a shaded sphere coloured by its
// temperature, seen through a pinhole camera, so a melt can be looked at
// without other software.
//
// Every pixel sample casts a ray and takes the nearest sphere it hits (exact
// ray-sphere depth, so intersecting spheres cut each other correctly). Work is
// split over bands of image rows, each band owned by one thread that visits
// its spheres in particle order, so the image is the same bit for bit at any
// OpenMP thread count.

#include <optional>

#include "camera.hpp"
#include "frame.hpp"
#include "image.hpp"

namespace molten::render {

// Lambert diffuse + ambient + a Blinn-Phong highlight, from one light fixed to
// the camera so that every view is lit alike.
struct Lighting {
  // Towards the light in camera coordinates (x right, y up, z into the
  // picture): from the upper left, behind the viewer.
  Vec3 direction{-0.45, 0.65, -0.6};
  double ambient = 0.3;
  double diffuse = 0.75;
  double specular = 0.3;
  double shininess = 48.0;
};

struct RenderSettings {
  int width = 960;
  int height = 540;
  // nullopt: default_camera() around the particles.
  std::optional<Camera> camera;
  double particle_radius = 0.5;  // r_o / 2 in the engine's units: touching spheres in a lattice
  // The colour map spans [t_min, t_max]; when t_max <= t_min, the frame's own
  // range over the particles with finite position and temperature.
  double t_min = 0.0;
  double t_max = 0.0;
  Rgb background{236, 236, 232};
  Lighting lighting;
  int supersample = 2;     // samples per pixel along each axis (anti-aliasing)
  bool colour_bar = true;  // the map from t_min (bottom) to t_max (top) along the right edge
};

// The camera render() uses when settings.camera is unset.
Camera default_camera(const FrameView& frame, const RenderSettings& settings);

// The temperature range the colour map spans for this frame; {0, 0} when no particle has one.
struct TemperatureRange {
  double min = 0.0;
  double max = 0.0;
};
TemperatureRange temperature_range(const FrameView& frame, const RenderSettings& settings);

// Renders the frame. Particles with a non-finite position, behind the camera,
// reaching back past it, or wholly outside the picture are skipped. Throws
// std::invalid_argument for a non-positive size, supersample or radius, or a
// camera that defines no view.
Image render(const FrameView& frame, const RenderSettings& settings);

}  // namespace molten::render
