#include "star/probes/ArmProbe.hpp"

namespace star {

// Out of line: one type_info for ArmProbe, in star_probes, for the cast from a plugin's object
// (loaded with RTLD_LOCAL) in a test.
ArmProbe::~ArmProbe() = default;

}  // namespace star
