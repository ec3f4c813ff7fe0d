// Excavation rate: the paper's 0.03 m2/s read as a gross rate, speed x
// diameter, the area the face sweeps (with the voids in it, 1 + e times the
// solid the face cuts), or the deck's 'rate' over the speed.  Tied to the
// distance travelled, so a stalled machine removes nothing.

#include "excavation_law.h"

namespace epb_excavation {
namespace {
class RateLaw : public ExcavationLaw {
 public:
  explicit RateLaw(double per_metre) : per_metre_(per_metre) {}
  double target_area(const ChamberReading &c) override { return c.target_area + per_metre_ * c.advance; }
  double nominal_area_per_metre() const override { return per_metre_; }

 private:
  double per_metre_;  // [m2/m]
};
}  // namespace

std::unique_ptr<ExcavationLaw> make_rate_law(const LawSettings &s) {
  return std::unique_ptr<ExcavationLaw>(new RateLaw(s.area_per_metre));
}

}  // namespace epb_excavation
