#include "paper/studies.h"

#include "core/error.h"
#include "paper/barrel_study.h"
#include "paper/sphere_study.h"

namespace gso::paper {

StudyTables analyseStudy(const std::string& what, const std::string& dir) {
  if (what == "barrel") return {writeBarrelStudyTables(dir), {"barrel_runs.csv", "barrel_cells.csv"}};
  if (what == "sphere") return {writeSphereStudyTables(dir), {"sphere_runs.csv", "sphere_cells.csv"}};
  throw UserError("gso analyse: unknown measure set '" + what + "' (barrel, sphere)");
}

}  // namespace gso::paper
