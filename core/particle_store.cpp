#include "particle_store.hpp"

#include <algorithm>
#include <stdexcept>

namespace molten {

template <class Self, class F>
void ParticleStore::for_each_column(Self& s, F&& f) {
  f(s.x), f(s.y), f(s.z), f(s.vx), f(s.vy), f(s.vz), f(s.fx), f(s.fy), f(s.fz);
  f(s.mass), f(s.psi), f(s.heat_rate), f(s.theta), f(s.n_neighbours), f(s.material), f(s.id);
  if (s.optional_.specific_heat) f(s.specific_heat);
  if (s.optional_.conductivity) f(s.conductivity);
}

void ParticleStore::resize(std::size_t n) {
  const std::size_t old = size();
  for_each_column(*this, [n](auto& column) { column.resize(n); });
  for (std::size_t i = old; i < n; ++i) {
    id[i] = next_id_++;
    mass[i] = 1.0;
  }
}

std::size_t ParticleStore::add(const ParticleInit& p) {
  if (!(p.mass > 0.0)) throw std::invalid_argument("particle store: mass must be positive");
  const std::size_t i = size();
  resize(i + 1);
  x[i] = p.position[0], y[i] = p.position[1], z[i] = p.position[2];
  vx[i] = p.velocity[0], vy[i] = p.velocity[1], vz[i] = p.velocity[2];
  mass[i] = p.mass;
  psi[i] = p.psi;
  material[i] = p.material;
  return i;
}

void ParticleStore::sync_next_id() {
  next_id_ = 0;
  for (const ParticleId pid : id) next_id_ = std::max(next_id_, pid + 1);
}

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  if (order.size() != size()) throw std::invalid_argument("particle store: permutation has the wrong length");
  for_each_column(*this, [order](auto& column) {
    using Column = std::remove_reference_t<decltype(column)>;
    Column moved(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) moved[i] = column[order[i]];
    column = std::move(moved);
  });
}

std::optional<std::size_t> ParticleStore::find(ParticleId pid) const {
  for (std::size_t i = 0; i < size(); ++i) {
    if (id[i] == pid) return i;
  }
  return std::nullopt;
}

std::size_t ParticleStore::bytes() const {
  std::size_t total = 0;
  for_each_column(*this, [&total](const auto& column) { total += column.capacity() * sizeof(column[0]); });
  return total + pair_records.capacity() * sizeof(double);
}

}  // namespace molten
