// The one reader of the drum's options, shared by the solver and tumbler-analyze.
#include "tumbler/config/drum.hpp"
#include "tumbler/config/error.hpp"
#include "tumbler/config/options.hpp"

#include <cstdio>
#include <vector>

namespace tumbler {

PetscErrorCode drum_set_from_options(DrumGeometry *drum)
{
  PetscFunctionBeginUser;
  char      centre[256];
  PetscBool set = PETSC_FALSE;
  std::snprintf(centre, sizeof centre, "%s", options::format_list(std::vector<double>{drum->cx, drum->cy}).c_str());
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Drum geometry (axis along z, end caps at z = 0 and W)", "drum");
  PetscCall(PetscOptionsReal("-drum_radius", options::help("inner radius R", "m").c_str(), "", drum->radius, &drum->radius, nullptr));
  PetscCall(PetscOptionsReal("-drum_length", options::help("axial length W", "m").c_str(), "", drum->length, &drum->length, nullptr));
  PetscCall(
      PetscOptionsReal("-drum_rpm", options::help("rotation rate, counter-clockwise seen from +z", "rev/min").c_str(), "", drum->rpm, &drum->rpm, nullptr));
  PetscCall(PetscOptionsString("-drum_center", options::help("centre x,y of the circular section", "m").c_str(), "", centre, centre, sizeof centre, &set));
  PetscOptionsEnd();
  PetscCall(options::check_range("-drum_radius", drum->radius, options::Range::positive(), "m"));
  PetscCall(options::check_range("-drum_length", drum->length, options::Range::positive(), "m"));
  PetscCall(options::check_range("-drum_rpm", drum->rpm, options::Range::closed(-1e4, 1e4), "rev/min"));
  if (set) {
    std::vector<double> c;
    PetscCall(options::parse_real_list("-drum_center", centre, &c));
    TUMBLER_CHECK_INPUT(c.size() == 2, "-drum_center = %s: give two numbers x,y [m]", centre);
    drum->cx = c[0];
    drum->cy = c[1];
  }
  PetscFunctionReturn(0);
}

} // namespace tumbler
