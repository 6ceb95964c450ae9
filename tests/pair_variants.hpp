#pragma once
// The pair models the parallel kernels are checked against the reference with:
// each one exercises another compiled kernel (heat scaling, weight, exponents,
// damping).

#include <vector>

#include "kernels/pair_model.hpp"

namespace molten::testing {

struct Variant {
  const char* name;
  PairModel model;
};

inline std::vector<Variant> variants() {
  std::vector<Variant> v;
  v.push_back({"seed", PairModel{}});
  PairModel dim;
  dim.heat_scaling = HeatScaling::dimension;
  v.push_back({"dimension", dim});
  PairModel sym;
  sym.heat_scaling = HeatScaling::symmetric;
  v.push_back({"symmetric", sym});
  PairModel sharp;
  sharp.material.weight = WeightKind::none;
  sharp.material.r_c = 1.5;
  v.push_back({"sharp cutoff", sharp});
  PairModel general;
  general.material.m = 3;
  general.material.n = 6;
  general.material.conductivity = 2.5;
  v.push_back({"m = 3, n = 6", general});
  PairModel damped;
  damped.pair_damping = 0.7;
  v.push_back({"pair damping", damped});
  return v;
}

}  // namespace molten::testing
