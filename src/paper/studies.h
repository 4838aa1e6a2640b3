// `gso analyse WHAT DIR`: the measures of a study over its runs, by the study's name.
#pragma once

#include <string>
#include <vector>

namespace gso::paper {

struct StudyTables {
  long long runs = 0;               // runs analysed
  std::vector<std::string> tables;  // the files written, under DIR
};

// "barrel": every run of a Barrel sweep (barrel_study.h); "sphere": the Sphere study's groups against their cells'
// unguided runs (sphere_study.h). Throws UserError for another name, naming the ones there are.
StudyTables analyseStudy(const std::string& what, const std::string& dir);

}  // namespace gso::paper
