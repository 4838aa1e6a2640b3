// Child processes without a shell: an argument vector goes to posix_spawnp as it is, so no character of an
// argument (quotes, `;`, `$(...)`) is ever interpreted. gso starts gnuplot and Slurm's sbatch this way.
#pragma once

#include <string>
#include <vector>

namespace gso {

struct ProcessResult {
  int exit_status = -1;  // the child's exit status; 128 + N when killed by signal N
  std::string out;       // its standard output
  std::string err;       // its standard error
};

// Runs argv[0] (looked up on PATH when it has no '/') with /dev/null on its standard input, collects its
// standard output and error, and waits for it. Throws UserError naming the program when it cannot be
// started (not installed, not executable).
ProcessResult runProcess(const std::vector<std::string>& argv);

// The full path of `program` on PATH, or "" when there is none (or it is not executable).
std::string findOnPath(const std::string& program);

// `arg` quoted for a POSIX shell script (single quotes; a ' inside becomes '\''), for the scripts gso writes
// for others to run (Slurm job scripts); gso itself never runs a shell.
std::string shellQuote(const std::string& arg);

}  // namespace gso
