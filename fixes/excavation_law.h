/* The excavation laws of fix chamber_delete: how much soil the screw
   conveyor takes out of the chamber.  A law sees the chamber and the advance
   at each check and answers with the area that should be gone by then; the
   fix gathers, chooses, deletes and counts.  One file a law:
   excavation_rate.cpp, excavation_solid.cpp, excavation_pressure.cpp,
   excavation_balance.cpp, excavation_epb.cpp.  See doc/fix_chamber_delete.md. */

#ifndef EPB_EXCAVATION_LAW_H
#define EPB_EXCAVATION_LAW_H

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace epb_excavation {

// What a law is told at a check of the chamber.
struct ChamberReading {
  double advance;       // [m] machine travel since the last check
  double pressure;      // [Pa] bulkhead pressure, mean since the last check (NaN: no bulkhead)
  double held_area;     // [m2] particle area in the chamber now, before this check's removal
  double fill;          // [m2] particle area in the chamber when the drive started
  double removed_area;  // [m2] removed so far
  double target_area;   // [m2] the law's target at the last check
};

// The deck's settings a law may use.
struct LawSettings {
  double area_per_metre;  // [m2/m] the gross area the face sweeps (speed x D), or rate / speed
  double porosity;        // planar porosity of the undisturbed ground at the tunnel (-1: not given)
  double diameter;        // [m] the machine's
  double p_target;        // [Pa] chamber pressure to hold (pressure, epb)
  double gain;            // removal change per relative pressure error (pressure, epb)
  double integral_gain;   // removal change per relative pressure error and diameter of advance (epb)
};

class ExcavationLaw {
 public:
  virtual ~ExcavationLaw() = default;
  // the area [m2] that should have been removed once this check is done
  virtual double target_area(const ChamberReading &c) = 0;
  // [m2/m] the area the law removes per metre of advance at nominal rate
  // (the target's growth between checks, for the output); 0 for balance
  virtual double nominal_area_per_metre() const = 0;
  // the chamber pressure the law holds [Pa], NaN where it holds none
  virtual double pressure_target() const { return NAN; }
  // the law's own state for the restart file, and its reading back
  virtual std::vector<double> state() const { return {}; }
  virtual void set_state(const std::vector<double> & /*saved*/) {}
};

// Removal factor limit of the servo laws: at most this times the nominal rate.
constexpr double MAX_RATE_FACTOR = 10.0;

std::unique_ptr<ExcavationLaw> make_rate_law(const LawSettings &s);
std::unique_ptr<ExcavationLaw> make_solid_law(const LawSettings &s);
std::unique_ptr<ExcavationLaw> make_pressure_law(const LawSettings &s);
std::unique_ptr<ExcavationLaw> make_balance_law(const LawSettings &s);
std::unique_ptr<ExcavationLaw> make_epb_law(const LawSettings &s);

}  // namespace epb_excavation

#endif
