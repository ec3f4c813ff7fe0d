// Excavation pressure: a proportional servo on the bulkhead pressure p.  The
// removal rate is the nominal rate times 1 + gain (p - p_target) / p_target,
// clamped to [0, MAX_RATE_FACTOR]: more is removed when the chamber is
// over-pressured, less when under.  Without integral action it settles
// below its target wherever the face brings in less than the nominal rate
// (see excavation_epb.cpp for the law that holds it).

#include <algorithm>
#include <cmath>

#include "excavation_law.h"

namespace epb_excavation {
namespace {
class PressureLaw : public ExcavationLaw {
 public:
  explicit PressureLaw(const LawSettings &s) : s_(s) {}
  double target_area(const ChamberReading &c) override {
    double factor = 1.0;
    if (std::isfinite(c.pressure))
      factor =
          std::min(std::max(1.0 + s_.gain * (c.pressure - s_.p_target) / s_.p_target, 0.0), MAX_RATE_FACTOR);
    return c.target_area + factor * s_.area_per_metre * c.advance;
  }
  double nominal_area_per_metre() const override { return s_.area_per_metre; }
  double pressure_target() const override { return s_.p_target; }

 private:
  LawSettings s_;
};
}  // namespace

std::unique_ptr<ExcavationLaw> make_pressure_law(const LawSettings &s) {
  return std::unique_ptr<ExcavationLaw>(new PressureLaw(s));
}

}  // namespace epb_excavation
