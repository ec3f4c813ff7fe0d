// Excavation epb: the earth-pressure-balance law.  The screw conveyor holds
// the chamber at a target pressure, the ground's own horizontal earth
// pressure at the axis times a support ratio (the deck measures it before
// the machine is placed), as an EPB operator holds the bulkhead cells at the
// face's earth pressure.
//
// Start-up: nothing is removed until the bulkhead pressure first reaches
// the target; the chamber fills as the machine advances, as a real EPB's
// does.  Then a proportional-integral servo on e = (p - p_target) /
// p_target scales the solid rate the face cuts, (1 - n) D per metre of
// advance:
//     removal per metre = (1 - n) D max(0, 1 + Kp e + Ki I),  I = integral of e ds / D
// The integral runs over the advance in diameters, not over time, so one
// gain serves every scene (a scene's time per diameter differs with its
// scale); at the machine's steady speed the two differ by the constant v / D.
// The integral term is clamped to [-1, MAX_RATE_FACTOR] (no wind-up while a
// jammed face keeps the chamber short), and the target never exceeds what
// the chamber holds (a short chamber owes no burst later).

#include <algorithm>
#include <cmath>

#include "excavation_law.h"

namespace epb_excavation {
namespace {
class EpbLaw : public ExcavationLaw {
 public:
  explicit EpbLaw(const LawSettings &s) : s_(s), solid_per_metre_((1.0 - s.porosity) * s.diameter) {}

  double target_area(const ChamberReading &c) override {
    if (!std::isfinite(c.pressure)) return c.target_area;
    const double e = (c.pressure - s_.p_target) / s_.p_target;
    if (!started_) {
      if (e < 0.0) return c.target_area;
      started_ = true;
    }
    integral_ += e * c.advance / s_.diameter;
    if (s_.integral_gain > 0.0)
      integral_ = std::min(std::max(integral_, -1.0 / s_.integral_gain), MAX_RATE_FACTOR / s_.integral_gain);
    const double factor =
        std::min(std::max(1.0 + s_.gain * e + s_.integral_gain * integral_, 0.0), MAX_RATE_FACTOR);
    const double target = c.target_area + factor * solid_per_metre_ * c.advance;
    return std::min(target, c.removed_area + c.held_area);
  }
  double nominal_area_per_metre() const override { return started_ ? solid_per_metre_ : 0.0; }
  double pressure_target() const override { return s_.p_target; }
  std::vector<double> state() const override { return {started_ ? 1.0 : 0.0, integral_}; }
  void set_state(const std::vector<double> &saved) override {
    started_ = saved.at(0) != 0.0;
    integral_ = saved.at(1);
  }

 private:
  LawSettings s_;
  double solid_per_metre_;  // [m2/m] (1 - n) D
  bool started_ = false;    // the chamber has reached its target once
  double integral_ = 0.0;   // integral of the relative pressure error over the advance, in diameters
};
}  // namespace

std::unique_ptr<ExcavationLaw> make_epb_law(const LawSettings &s) {
  return std::unique_ptr<ExcavationLaw>(new EpbLaw(s));
}

}  // namespace epb_excavation
