// Excavation balance: what the face imports, measured.  The chamber's
// particle area is held at the fill it had when the drive started, and each
// check removes what exceeds it (nothing when the chamber runs short).  How
// much of the swept soil enters the chamber is then the soil's answer; but
// the chamber pressure is whatever that fill carries (a fifth of the
// ground's earth pressure at every scene so far), not the ground's.

#include <algorithm>

#include "excavation_law.h"

namespace epb_excavation {
namespace {
class BalanceLaw : public ExcavationLaw {
 public:
  double target_area(const ChamberReading &c) override {
    return c.removed_area + std::max(c.held_area - c.fill, 0.0);
  }
  double nominal_area_per_metre() const override { return 0.0; }
};
}  // namespace

std::unique_ptr<ExcavationLaw> make_balance_law(const LawSettings & /*s*/) {
  return std::unique_ptr<ExcavationLaw>(new BalanceLaw());
}

}  // namespace epb_excavation
