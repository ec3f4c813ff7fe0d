// Excavation solid: the gross rate times (1 - n), n the planar porosity of
// the undisturbed ground at the tunnel: the solid the face cuts.

#include "excavation_law.h"

namespace epb_excavation {

std::unique_ptr<ExcavationLaw> make_solid_law(const LawSettings &s) {
  LawSettings solid = s;
  solid.area_per_metre *= 1.0 - s.porosity;
  return make_rate_law(solid);
}

}  // namespace epb_excavation
