// jointdyn/core/display_units.hpp: the --units choice: what tables and plots show for each kind
// of quantity (JSON and CSV stay SI; the math works in SI). shown = si * per_si.
#pragma once
#include <array>
#include <string>

#include "core/units.hpp"

namespace jointdyn::units {

//! Kinds of quantity a table or plot may show in another unit than SI.
enum class Quantity {
  Angle,            //!< rad | deg
  AngularVelocity,  //!< rad/s | rpm | deg/s
  Current,          //!< A | mA
  Frequency,        //!< rad/s | Hz (of a frequency response: w or f)
  Time,             //!< s | ms
};
constexpr int kNumQuantities = 5;

//! A display unit: its label and how many of it make one SI unit.
struct Unit {
  const char* label;  //!< "deg"
  double per_si;      //!< shown = si * per_si (deg: 180/pi per rad)
  Quantity quantity;
};

//! Every accepted unit, SI first within each quantity.
const std::array<Unit, 11>& unit_table();
//! "rad, deg (angle); rad/s, rpm, deg/s (angular velocity); A, mA (current); rad/s, Hz (frequency); s, ms (time); or SI"
std::string accepted_units_text();

//! The units a run shows, one per quantity; SI unless set.
class DisplayUnits {
 public:
  DisplayUnits();
  const Unit& of(Quantity q) const { return u_[static_cast<int>(q)]; }
  double show(Quantity q, double si) const { return si * of(q).per_si; }
  const char* label(Quantity q) const { return of(q).label; }
  bool is_si() const;
  //! "deg, rpm, mA, rad/s, s": the choice in quantity order, for headers and notes.
  std::string text() const;
  //! Parse a --units value: comma-separated labels, at most one per quantity, any order, e.g.
  //! "deg,rpm,mA" or "Hz". "rad/s" means angular velocity and frequency in rad/s (whichever is
  //! not given otherwise); "SI" (or "") keeps everything SI. Throws InputError(where, ...) naming
  //! the bad token and listing the accepted units.
  static DisplayUnits parse(const std::string& text, const std::string& where = "--units");

 private:
  std::array<Unit, kNumQuantities> u_;
};

//! The display quantity of a fit channel ("position" -> Angle, "velocity" -> AngularVelocity,
//! "current" -> Current); false for channels shown as they are (frf_magnitude_dB, frf_phase_deg).
bool channel_quantity(const std::string& channel, Quantity* q);
//! The unit label of a channel's figures as fitted ("rad", "rad/s", "A"; "dB", "deg" for
//! frf_magnitude_dB, frf_phase_deg), "" when unknown.
std::string channel_si_unit(const std::string& channel);
}  // namespace jointdyn::units
