#include "scene/scene_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scene/toml_reader.hpp"

namespace molten::scene {
namespace {

constexpr int kMaxCells = 4096;

HeatScaling read_scaling(TableReader& t) {
  const std::string scaling = t.choice("heat_scaling", "seed", {"seed", "dimension", "symmetric"});
  return scaling == "seed" ? HeatScaling::seed : scaling == "dimension" ? HeatScaling::dimension : HeatScaling::symmetric;
}

// K as three rows [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], symmetric.
std::optional<ConductivityTensor> read_tensor(TableReader& t) {
  const auto rows = t.rows("conductivity_tensor", 3);
  if (!rows) return std::nullopt;
  const auto& r = *rows;
  if (r.size() != 3) {
    t.error("conductivity_tensor", "expected three rows of three numbers", "e.g. [[4, 0, 0], [0, 1, 0], [0, 0, 1]]");
    return std::nullopt;
  }
  const double scale = std::abs(r[0][0]) + std::abs(r[1][1]) + std::abs(r[2][2]);
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = a + 1; b < 3; ++b) {
      if (std::abs(r[a][b] - r[b][a]) > 1e-12 * scale) {
        t.error("conductivity_tensor", "the tensor must be symmetric (row " + std::to_string(a + 1) + ", column " +
                                           std::to_string(b + 1) + " differs from its mirror)");
        return std::nullopt;
      }
    }
  }
  ConductivityTensor k{r[0][0], r[1][1], r[2][2], r[0][1], r[0][2], r[1][2]};
  PairModel probe;
  probe.material.conductivity_tensor = k;
  try {
    probe.validate();
  } catch (const std::invalid_argument& e) {
    t.error("conductivity_tensor", "the tensor must be positive semi-definite", "heat would flow uphill along some direction");
    return std::nullopt;
  }
  return k;
}

// Material `index` of the scene: 0 is PairModel::material, the rest other_materials.
void read_material(TableReader t, Scene& s, std::size_t index) {
  Material m;
  const std::string name = t.text("name", index == 0 ? "material" : "material " + std::to_string(index));
  if (std::find(s.material_names.begin(), s.material_names.end(), name) != s.material_names.end()) {
    t.error("name", "a material named \"" + name + "\" is already defined", "give each [[material]] its own name");
  }
  s.material_names.push_back(name);
  m.e_o = t.number("e_o", 1.0, Range::positive());
  m.r_o = t.number("r_o", 1.0, Range::positive());
  m.m = static_cast<int>(t.integer("m", 2, 1, 31));
  m.n = static_cast<int>(t.integer("n", 4, 2, 32));
  if (m.m >= m.n) t.error("n", "the exponents need m < n (m = " + std::to_string(m.m) + ")", "the seed uses m = 2, n = 4");
  m.h = t.number("h", 12.0, Range::positive());
  m.weight = t.choice("weight", "cubic", {"cubic", "none"}) == "cubic" ? WeightKind::cubic : WeightKind::none;
  m.r_a = t.number("r_a", m.r_o, Range::positive());
  m.r_b = t.number("r_b", std::sqrt(3.0) * m.r_o, Range::positive());
  if (m.weight == WeightKind::cubic && m.r_b <= m.r_a) {
    t.error("r_b", "r_b must exceed r_a (r_a = " + std::to_string(m.r_a) + ")", "the seed uses r_a = r_o, r_b = sqrt(3) r_o");
  }
  m.r_c = t.number("r_c", m.r_b, Range::positive());
  m.specific_heat = t.number("specific_heat", 1.0, Range::positive());
  m.conductivity = t.number("conductivity", 1.0, Range::non_negative());
  m.conductivity_tensor = read_tensor(t);
  if (m.conductivity_tensor && t.has("conductivity")) {
    t.error("conductivity_tensor", "give conductivity or conductivity_tensor, not both");
  }
  const std::string validity = t.choice("validity", "error", {"error", "clamp", "gas"});
  m.validity = validity == "error" ? Validity::error : validity == "clamp" ? Validity::clamp : Validity::gas;
  m.expansion = t.number("expansion", 0.0);
  if (std::abs(m.expansion) * m.h * m.e_o > 0.5) {
    t.error("expansion", "|expansion| h e_o = " + std::to_string(std::abs(m.expansion) * m.h * m.e_o) + " exceeds 0.5",
            "eq. 6.15 is linear in psi: keep r_o within a factor 1/2 of its value at psi = 0");
  }
  if (m.expansion != 0.0 && m.weight != WeightKind::cubic) {
    t.error("expansion", "thermal expansion needs the cubic weight", "r_a and r_b scale with r_o");
  }
  const HeatScaling scaling = read_scaling(t);
  const HeatWeight heat_weight =
      t.choice("heat_weight", "full", {"full", "smooth"}) == "full" ? HeatWeight::full : HeatWeight::smooth;
  if (index == 0) {
    s.model.material = m;
    s.model.heat_scaling = scaling;
    s.model.heat_weight = heat_weight;
  } else {
    // What the kernel and the heat sum share must be one choice for the scene.
    const Material& first = s.model.material;
    if (m.m != first.m || m.n != first.n) t.error("m", "every material needs the first one's exponents m, n");
    if (m.weight != first.weight) t.error("weight", "every material needs the first one's weight");
    if (m.validity != first.validity) t.error("validity", "every material needs the first one's validity policy");
    if (t.has("heat_scaling") && scaling != s.model.heat_scaling) {
      t.error("heat_scaling", "the heat scaling is one for the scene", "set it on the first material only");
    }
    if (t.has("heat_weight") && heat_weight != s.model.heat_weight) {
      t.error("heat_weight", "the heat weight is one for the scene", "set it on the first material only");
    }
    if (m.conductivity_tensor || first.conductivity_tensor) {
      t.error("conductivity_tensor", "a conductivity tensor needs a scene of one material");
    }
    if (m.weight != WeightKind::cubic) t.error("weight", "several materials need the cubic weight", "r_a and r_b are mixed");
    s.model.other_materials.push_back(m);
  }
  t.finish();
}

void read_body(TableReader t, Scene& s, std::size_t index) {
  Body b;
  b.material = t.text("material", s.material_names.front());
  const auto named = std::find(s.material_names.begin(), s.material_names.end(), b.material);
  if (named == s.material_names.end()) {
    t.error("material", "no material named \"" + b.material + "\"",
            closest_match(b.material, s.material_names).empty()
                ? "define it with [[material]] name = \"" + b.material + "\""
                : "did you mean \"" + closest_match(b.material, s.material_names) + "\"?");
  } else {
    b.material_index = static_cast<std::int32_t>(named - s.material_names.begin());
  }
  const Material& mat = s.model.material_at(static_cast<std::size_t>(b.material_index));
  const std::string shape = t.choice("shape", "block", {"block", "sphere", "sheet", "data"});
  b.shape = shape == "block"    ? BodyShape::block
            : shape == "sphere" ? BodyShape::sphere
            : shape == "sheet"  ? BodyShape::sheet
                                : BodyShape::data;
  if (b.shape == BodyShape::data) {
    b.file = t.text("file", "");
    if (b.file.empty()) t.error("file", "a data body needs the LAMMPS data file to read", "file = \"start.data\"");
    const std::filesystem::path base = std::filesystem::path(s.file).parent_path();
    if (!b.file.empty() && std::filesystem::path(b.file).is_relative()) b.file = (base / b.file).string();
  } else if (b.shape == BodyShape::sheet) {
    b.lattice = LatticeKind::hex_sheet;
    if (t.has("lattice")) t.choice("lattice", "hex", {"hex"});
  } else {
    b.lattice = t.choice("lattice", "fcc", {"fcc", "hcp"}) == "fcc" ? LatticeKind::fcc : LatticeKind::hcp;
  }
  if (b.shape == BodyShape::sphere) {
    b.centre = t.vec3("centre", Vec3::Zero());
    b.radius = t.number("radius", 3.0, Range::positive());
  } else if (b.shape != BodyShape::data) {
    b.origin = t.vec3("origin", Vec3::Zero());
    b.cells = t.int3("cells", {4, 4, b.shape == BodyShape::sheet ? 1 : 4}, 1, kMaxCells);
  }
  // A data body's masses and velocities come from its file.
  if (b.shape != BodyShape::data) {
    b.velocity = t.vec3("velocity", Vec3::Zero());
    b.mass = t.number("mass", 1.0, Range::positive());
  }
  const std::optional<double> psi = t.optional_number("psi");
  const std::optional<double> temperature = t.optional_number("temperature");
  if (psi && temperature) t.error("temperature", "give psi or temperature, not both");
  b.psi = psi ? *psi : temperature ? *temperature * mat.specific_heat * b.mass : 0.0;
  if (b.shape == BodyShape::data) b.temperature = temperature;
  const double limit = mat.h * mat.e_o;
  if (b.psi >= limit && mat.validity == Validity::error) {
    t.error(psi ? "psi" : "temperature", "psi = " + std::to_string(b.psi) + " is at or above h e_o = " + std::to_string(limit),
            "the model holds for psi < h e_o (eq. 6.13): lower it, raise e_o or h, or set the material's validity to \"clamp\" or \"gas\"");
  }
  b.jitter = t.number("jitter", 0.0, Range::non_negative());
  b.seed = static_cast<std::uint64_t>(t.integer("seed", static_cast<long>(index) + 1, 0, 1L << 62));
  t.finish();
  s.bodies.push_back(b);
}

Schedule read_schedule(TableReader& t, const std::string& key, double fallback) {
  const toml::node* n = t.node(key);
  if (n == nullptr) return Schedule(fallback);
  if (n->is_number()) return Schedule(t.number(key, fallback));
  const auto rows = t.rows(key, 2);
  if (!rows) return Schedule(fallback);
  std::vector<double> times, values;
  for (const auto& r : *rows) times.push_back(r[0]), values.push_back(r[1]);
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (!(times[k] > times[k - 1])) {
      t.error(key, "schedule times must increase strictly", "sort the [time, value] pairs by time");
      return Schedule(fallback);
    }
  }
  return Schedule(times, values);
}

void read_object(TableReader t, Scene& s, std::size_t index) {
  CollisionObject o;
  o.name = t.text("name", "object " + std::to_string(index));
  const std::string shape = t.choice("shape", "plane", {"plane", "sphere", "box"});
  o.shape = shape == "plane" ? ObjectShape::plane : shape == "sphere" ? ObjectShape::sphere : ObjectShape::box;
  const Vec3 anchor = o.shape == ObjectShape::plane ? t.vec3("point", Vec3::Zero()) : t.vec3("centre", Vec3::Zero());
  if (o.shape == ObjectShape::plane) {
    const Vec3 n = t.vec3("normal", Vec3::UnitZ());
    if (n.norm() == 0.0) t.error("normal", "the normal must not be zero");
    o.normal = n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3(Vec3::UnitZ());
  } else if (o.shape == ObjectShape::sphere) {
    o.radius = t.number("radius", 1.0, Range::positive());
  } else {
    o.half_extent = 0.5 * t.vec3("size", Vec3::Constant(2.0));
    if ((o.half_extent.array() <= 0.0).any()) t.error("size", "every edge of a box must be positive");
  }
  const std::optional<Vec3> velocity = t.optional_vec3("velocity");
  const auto path = t.rows("path", 4);
  if (velocity && path) t.error("path", "give velocity or path, not both");
  if (path) {
    std::vector<double> times;
    std::vector<Vec3> points;
    for (const auto& r : *path) times.push_back(r[0]), points.emplace_back(r[1], r[2], r[3]);
    bool increasing = true;
    for (std::size_t k = 1; k < times.size(); ++k) increasing = increasing && times[k] > times[k - 1];
    if (increasing) {
      o.path = MotionPath(times, points);
    } else {
      t.error("path", "path times must increase strictly", "rows are [time, x, y, z]");
    }
  } else {
    o.path = MotionPath::constant_velocity(anchor, velocity.value_or(Vec3::Zero()));
  }
  o.restitution = t.number("restitution", 0.5, Range::unit());
  o.friction = t.number("friction", 0.3, Range::non_negative());
  o.collides = t.boolean("collides", true);
  if (auto heat = t.table("heat")) {
    ObjectHeat h;
    h.temperature = read_schedule(*heat, "temperature", 0.0);
    h.conductance = heat->number("conductance", 1.0, Range::non_negative());
    h.contact_distance = heat->number("contact_distance", 0.25, Range::non_negative());
    heat->finish();
    o.heat = h;
  }
  t.finish();
  s.environment.objects.push_back(std::move(o));
}

void read_source(TableReader t, Scene& s, std::size_t index) {
  RegionSource r;
  r.name = t.text("name", "source " + std::to_string(index));
  r.shape = t.choice("shape", "sphere", {"sphere", "box"}) == "sphere" ? ObjectShape::sphere : ObjectShape::box;
  r.centre = t.vec3("centre", Vec3::Zero());
  if (r.shape == ObjectShape::sphere) {
    r.radius = t.number("radius", 1.0, Range::positive());
  } else {
    r.half_extent = 0.5 * t.vec3("size", Vec3::Constant(2.0));
  }
  r.power = t.number("power", 1.0);
  r.start = t.number("start", 0.0, Range::non_negative());
  r.end = t.number("end", std::numeric_limits<double>::infinity(), Range::non_negative());
  if (r.end <= r.start) t.error("end", "end must come after start");
  t.finish();
  s.environment.heat.regions.push_back(r);
}

void read_output(TableReader t, Scene& s) {
  Outputs& o = s.outputs;
  o.dir = t.text("dir", o.dir);
  o.thermo_every = t.integer("thermo_every", o.thermo_every, 0, 1L << 40);
  o.frames_every = t.integer("frames_every", o.frames_every, 0, 1L << 40);
  o.checkpoint_every = t.integer("checkpoint_every", o.checkpoint_every, 0, 1L << 40);
  if (const toml::node* f = t.node("formats")) {
    o.xyz = o.vtk = o.png = false;
    const auto* a = f->as_array();
    for (std::size_t k = 0; a != nullptr && k < a->size(); ++k) {
      const auto* v = a->get(k)->as_string();
      const std::string name = v ? v->get() : "";
      if (name == "xyz") o.xyz = true;
      else if (name == "vtk") o.vtk = true;
      else if (name == "png") o.png = true;
      else if (name == "lammps") o.lammps = true;
      else t.error("formats", "unknown format \"" + name + "\"", "choose from \"xyz\", \"vtk\", \"png\", \"lammps\"");
    }
    if (a == nullptr) t.error("formats", "expected a list of strings", "e.g. [\"xyz\", \"png\"]");
  }
  if (auto c = t.table("camera")) {
    Camera& cam = o.camera;
    const std::optional<Vec3> position = c->optional_vec3("position");
    cam.automatic = !position;
    cam.position = position.value_or(cam.position);
    cam.look_at = c->vec3("look_at", cam.look_at);
    cam.up = c->vec3("up", cam.up);
    cam.fov_degrees = c->number("fov", cam.fov_degrees, {1.0, 170.0});
    cam.width = static_cast<int>(c->integer("width", cam.width, 16, 8192));
    cam.height = static_cast<int>(c->integer("height", cam.height, 16, 8192));
    cam.t_min = c->number("t_min", cam.t_min);
    cam.t_max = c->number("t_max", cam.t_max);
    c->finish();
  }
  t.finish();
}

Scene read(const toml::table& root, const std::string& file) {
  Report report(file);
  Scene s;
  s.file = file;
  TableReader top(root, "", report);
  s.name = top.text("name", "scene");
  s.description = top.text("description", "");
  if (auto u = top.table("units")) {
    s.units.length = u->text("length", s.units.length);
    s.units.energy = u->text("energy", s.units.energy);
    s.units.mass = u->text("mass", s.units.mass);
    s.units.time = u->text("time", s.units.time);
    u->finish();
  }
  std::vector<TableReader> materials = top.tables("material");
  if (materials.empty()) s.material_names.push_back("material");
  for (std::size_t k = 0; k < materials.size(); ++k) read_material(materials[k], s, k);
  if (materials.size() > 1 && s.model.heat_scaling == HeatScaling::symmetric) {
    materials.front().error("heat_scaling", "several materials are available with the seed and dimension scalings");
  }
  if (s.model.heat_weight == HeatWeight::smooth) {
    TableReader& first = materials.front();
    if (s.model.material.weight != WeightKind::cubic) first.error("heat_weight", "the smooth heat weight needs the cubic weight");
    if (s.model.heat_scaling == HeatScaling::symmetric) {
      first.error("heat_weight", "the smooth heat weight is available with the seed and dimension scalings");
    }
  }
  if (s.model.mixed_pairs() && s.model.heat_scaling == HeatScaling::symmetric && materials.size() == 1) {
    materials.front().error("expansion", "thermal expansion is available with the seed and dimension scalings");
  }
  const std::vector<TableReader> bodies = top.tables("body");
  for (std::size_t k = 0; k < bodies.size(); ++k) read_body(bodies[k], s, k);
  if (bodies.empty()) top.error("body", "the scene has no particles", "add a [[body]] table");
  // The `dimension` heat scaling uses d = 2 for a scene of sheets only.
  const bool flat = !s.bodies.empty() && std::all_of(s.bodies.begin(), s.bodies.end(),
                                                      [](const Body& b) { return b.shape == BodyShape::sheet; });
  s.model.dimension = flat ? 2 : 3;

  if (auto b = top.table("box")) {
    const Vec3 lo = b->vec3("lo", Vec3::Zero()), hi = b->vec3("hi", Vec3::Ones());
    std::array<bool, 3> periodic{false, false, false};
    if (const toml::node* p = b->node("periodic")) {
      const auto* a = p->as_array();
      if (p->is_boolean()) {
        periodic.fill(p->as_boolean()->get());
      } else if (a != nullptr && a->size() == 3 && a->is_homogeneous(toml::node_type::boolean)) {
        for (std::size_t k = 0; k < 3; ++k) periodic[k] = a->get(k)->as_boolean()->get();
      } else {
        b->error("periodic", "expected true, false or three of them", "e.g. [true, true, false]");
      }
    }
    if ((hi.array() <= lo.array()).any()) b->error("hi", "every edge of the box needs hi > lo");
    else s.box = Box(lo, hi, periodic);
    b->finish();
  }
  if (auto f = top.table("forces")) {
    s.environment.body.gravity = f->vec3("gravity", Vec3::Zero());
    s.environment.body.drag = f->number("drag", 0.0, Range::non_negative());
    s.model.pair_damping = f->number("pair_damping", 0.0, Range::non_negative());
    s.environment.particle_radius = f->number("contact_radius", 0.5 * s.model.material.r_o, Range::positive());
    f->finish();
  } else {
    s.environment.particle_radius = 0.5 * s.model.material.r_o;
  }
  const std::vector<TableReader> objects = top.tables("object");
  for (std::size_t k = 0; k < objects.size(); ++k) read_object(objects[k], s, k);
  const std::vector<TableReader> sources = top.tables("source");
  for (std::size_t k = 0; k < sources.size(); ++k) read_source(sources[k], s, k);

  bool substeps_given = false;
  if (auto h = top.table("heat")) {
    substeps_given = h->has("substeps");
    s.integrator.heat = h->boolean("enabled", true);
    s.environment.heat.dissipation = h->number("dissipation", 0.0, Range::non_negative());
    if (const toml::node* sub = h->node("substeps"); sub != nullptr && sub->is_string()) {
      s.auto_heat_substeps = h->choice("substeps", "auto", {"auto"}) == "auto";
    } else {
      s.integrator.heat_substeps = static_cast<int>(h->integer("substeps", 1, 1, 100000));
    }
    h->finish();
  }
  if (auto r = top.table("run")) {
    s.integrator.dt = r->number("dt", s.integrator.dt, Range::positive());
    const std::optional<double> duration = r->optional_number("duration", Range::positive());
    s.steps = r->integer("steps", s.steps, 0, 1L << 50);
    if (duration && r->has("steps")) r->error("duration", "give steps or duration, not both");
    if (duration) {
      // Held to the range of `steps`: lround() beyond long's range gives an unspecified (negative) count.
      const double steps = std::round(*duration / s.integrator.dt);
      if (steps <= static_cast<double>(1L << 50)) {
        s.steps = static_cast<long>(steps);
      } else {
        r->error("duration", "duration / dt is more than 2^50 steps", "check the units of duration and dt");
      }
    }
    s.integrator.scheme = r->choice("integrator", "velocity_verlet", {"velocity_verlet", "symplectic_euler"}) ==
                                  "velocity_verlet"
                              ? Scheme::velocity_verlet
                              : Scheme::symplectic_euler;
    s.integrator.mechanics = r->boolean("mechanics", true);
    s.path = r->choice("path", "parallel", {"parallel", "reference"}) == "parallel" ? Path::parallel : Path::reference;
    if (r->has("preset")) {
      const std::string name = r->choice("preset", "balanced", {"draft", "balanced", "accurate"});
      s.preset = name == "draft" ? Preset::draft : name == "accurate" ? Preset::accurate : Preset::balanced;
      for (const char* key : {"dt", "precision"}) {
        if (r->has(key)) r->error(key, std::string("a preset sets ") + key, "give the preset or " + std::string(key) + ", not both");
      }
      if (substeps_given) {
        r->error("preset", "a preset sets the heat substeps", "remove [heat] substeps or the preset");
      }
    }
    if (r->choice("precision", "double", {"double", "mixed"}) == "mixed") {
      if (mixed_precision_covers(s.model)) {
        s.integrator.precision = Precision::mixed;
      } else {
        r->error("precision", kMixedPrecisionCovers, "use precision = \"double\" for this scene");
      }
    }
    r->finish();
  }
  if (auto n = top.table("neighbours")) {
    s.neighbours.skin = n->number("skin", s.neighbours.skin, Range::non_negative());
    s.neighbours.reorder_every = static_cast<int>(n->integer("reorder_every", s.neighbours.reorder_every, 0, 1 << 20));
    n->finish();
  }
  if (auto o = top.table("output")) read_output(*o, s);
  if (!s.integrator.mechanics && !(s.integrator.heat && s.model.conducts())) {
    top.error("run", "with mechanics off and no heat flow there is nothing to integrate",
              "set run.mechanics = true or give the material a conductivity");
  }
  top.finish();
  if (!report.ok()) throw SceneError(report.diagnostics());
  return s;
}

}  // namespace

Scene read_scene_text(std::string_view text, const std::string& name) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw SceneError({{name, static_cast<long>(e.source().begin.line), static_cast<long>(e.source().begin.column), "",
                       std::string(e.description()), "the file is not valid TOML"}});
  }
  return read(root, name);
}

Scene read_scene_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({{path, 0, 0, "", "cannot open the scene file", "check the path"}});
  std::ostringstream text;
  text << in.rdbuf();
  return read_scene_text(text.str(), path);
}

void scale_scene(Scene& s, int factor) {
  if (factor < 1) throw std::invalid_argument("scale must be a whole number >= 1");
  const int cells = factor;
  const double f = static_cast<double>(cells);
  const bool flat = s.model.dimension == 2;
  for (Body& b : s.bodies) {
    b.origin *= f;
    b.centre *= f;
    b.radius *= f;
    for (int k = 0; k < 3; ++k) {
      if (!(b.shape == BodyShape::sheet && k == 2)) b.cells[static_cast<std::size_t>(k)] *= cells;
    }
  }
  for (CollisionObject& o : s.environment.objects) {
    o.radius *= f;
    o.half_extent *= f;
    o.path.scale(f);
  }
  for (RegionSource& r : s.environment.heat.regions) {
    r.centre *= f;
    r.radius *= f;
    r.half_extent *= f;
    r.power *= flat ? f * f : f * f * f;  // as the particles in the region grow
  }
  if (s.box) s.box = Box(s.box->lo() * f, s.box->hi() * f, {s.box->periodic(0), s.box->periodic(1), s.box->periodic(2)});
  s.outputs.camera.position *= f;
  s.outputs.camera.look_at *= f;
}

}  // namespace molten::scene
