// The April-2007 Sphere in ODE 0.16 (ode_sphere.h) through the manoeuvres of manoeuvres.h. A third argument runs
// it at another step (ode_sphere.h says how the contact and the servo are converted).
//   usage: gso_ode_2007 [coast|sine|all] [phases] [dt]
#include <cstdio>
#include <cstdlib>

#include "manoeuvres.h"
#include "ode_sphere.h"

using namespace ode_check;

int main(int argc, char** argv) {
  Selection selection;
  if (!parseSelection(argc, argv, "gso_ode_2007", selection)) return 2;
  const double dt = argc > 3 ? std::atof(argv[3]) : kDt;
  if (!(dt > 0.0 && dt <= 0.05)) {
    std::fprintf(stderr, "gso_ode_2007: dt '%s' is not a step in (0, 0.05] s\n", argv[3]);
    return 2;
  }
  OdeSphere sphere(dt);
  runSelection(sphere, selection, "ode");
  return 0;
}
