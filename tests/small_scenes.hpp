#pragma once
// Small scenes written for tests: fast, and each switching on many features.

namespace molten::testing {

// An open block on a hot plate under gravity, with pair damping, drag, a
// region source and dissipation; seed scaling (so the conduction imbalance
// is non-zero); 864 particles.
inline constexpr const char* kEverySourceScene = R"(
name = "every_source"
[[material]]
r_b = 1.3
conductivity = 2.0
[[body]]
cells = [6, 6, 6]
origin = [0, 0, 0.5]
temperature = 1.0
jitter = 0.02
velocity = [0.0, 0.0, -0.2]
[forces]
gravity = [0.0, 0.0, -0.1]
pair_damping = 0.3
drag = 0.01
[[object]]
name = "plate"
shape = "plane"
restitution = 0.2
friction = 0.5
[object.heat]
temperature = [[0.0, 2.0], [1.0, 5.0]]
conductance = 0.5
[[object]]
name = "pusher"
shape = "sphere"
radius = 1.5
path = [[0.0, -3.0, 4.0, 3.0], [3.0, 2.0, 4.0, 3.0]]
[[source]]
name = "lamp"
shape = "sphere"
centre = [4, 4, 4]
radius = 2.5
power = 3.0
[heat]
dissipation = 0.05
[run]
dt = 0.01
)";

}  // namespace molten::testing
