// The model families of `tfem bench --only scaling`, as TOML text (docs/model-format.md):
// the FPU chain of models/fpu.toml with m stiff springs (2m masses), and gravitational
// N-body problems in 3D (natural form, constant diagonal mass matrix).
#pragma once
#include <string>

namespace bench {

struct scaling_model {
  std::string family;  // "fpu" or "nbody"
  std::string name;    // the model's `name`, e.g. "fpu_m8", "nbody_20"
  int size = 0;        // m (FPU) or the number of bodies
  int n_state = 0;     // 2 * degrees of freedom
  double h = 0.0;      // step size of the runs
  std::string toml;
};

// GNI I.5.1 generalised to m stiff springs: omega = 50, only the first stiff spring and its
// soft neighbour excited (models/fpu.toml's initial values for every m). h = 0.01 (h omega = 0.5).
scaling_model fpu_model(int m);

// N = 6: the outer solar system of models/solar_system.toml (GNI Table 2.1). N = 3: its
// Sun, Jupiter and Saturn. Other N: a central mass 1 and N - 1 planets of masses
// 1e-5..4e-5 on near-circular orbits (semi-major axes 3 * 1.25^j AU, mutual spacing over
// nine mutual Hill radii; small eccentricities and inclinations, phases by the golden angle,
// all deterministic), in the same units (AU, days, solar masses). h = 10 days.
scaling_model nbody_model(int bodies);

}  // namespace bench
