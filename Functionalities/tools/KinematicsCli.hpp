#pragma once
// star-kinematics' request handling as a function, so that the program and a fuzz target run
// the same code: the command line in argv, batch input from `in`, every answer to `out` (one
// JSON object per line), warnings and CLI11's usage text to `err`.
#include <iosfwd>

namespace star::tools {

// Returns the exit code: 0 success, 1 a computation failed, 2 usage or set-up error, 3 the
// answers could not be written on `out` (closed, full, a broken pipe). Every
// request gets exactly one answer on `out`, also for input that is not valid UTF-8; only
// --help prints text instead.
int runKinematicsCli(int argc, const char* const* argv, std::istream& in, std::ostream& out,
                     std::ostream& err);

}  // namespace star::tools
