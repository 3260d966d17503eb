// jointdyn/io/writers/fit_units.cpp
#include "io/writers/fit_units.hpp"

#include <cstdio>

#include "io/writers/output.hpp"

namespace jointdyn::io {
std::string with_channel_units(const std::string& table, const std::vector<identify::ChannelFit>& totals,
                               const units::DisplayUnits& shown) {
  std::string out = table;
  for (const auto& c : totals) {
    // FitSummary::FullReport writes "  %-18s fit %6.2f %%  rms %-12s noise %s\n" per channel.
    char head[64];
    std::snprintf(head, sizeof head, "\n  %-18s fit ", c.channel.c_str());
    const size_t at = out.find(head);
    if (at == std::string::npos) continue;
    const size_t rms = out.find("  rms ", at + 1), eol = out.find('\n', at + 1);
    if (rms == std::string::npos || eol == std::string::npos || rms > eol) continue;
    units::Quantity q;
    const bool convert = units::channel_quantity(c.channel, &q);
    const std::string unit = convert ? shown.label(q) : units::channel_si_unit(c.channel);
    const double k = convert ? shown.show(q, 1.0) : 1.0;
    const std::string suffix = unit.empty() ? "" : " " + unit;
    char b[160];
    std::snprintf(b, sizeof b, "  rms %-12s noise %s", (format_number(k * c.rms, 4) + suffix).c_str(),
                  (format_number(k * c.noise, 3) + suffix).c_str());
    out.replace(rms, eol - rms, b);
  }
  return out;
}
}  // namespace jointdyn::io
