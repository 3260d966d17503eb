// jointdyn/io/render/svg_chart.cpp
#include "io/render/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "io/writers/output.hpp"

namespace jointdyn::io {
namespace {

constexpr double kLeft = 78, kRight = 18, kTop = 44, kBottom = 46;  // plot-area margins [px]

std::string px(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string axis_text(const ChartAxis& a) { return a.unit.empty() ? a.label : a.label + " [" + a.unit + "]"; }

std::string tick_text(double v, bool log) {
  char b[32];
  if (log) {
    const int e = static_cast<int>(std::round(std::log10(v)));
    if (e >= 0 && e <= 4) std::snprintf(b, sizeof b, "%.0f", std::pow(10.0, e));
    else if (e < 0 && e >= -3) std::snprintf(b, sizeof b, "%.*f", -e, std::pow(10.0, e));
    else std::snprintf(b, sizeof b, "1e%d", e);
    return b;
  }
  if (std::abs(v) < 1e-12) return "0";
  std::snprintf(b, sizeof b, "%.3g", v);  // 0.0004, 2e-05, 1.5, 250, 1e+04
  return b;
}

//! Maps data values to pixels along one axis.
struct Scale {
  double lo = 0, hi = 1;  //!< data range (log10 of it when log)
  double p0 = 0, p1 = 1;  //!< pixel range
  bool log = false;
  bool valid(double v) const { return std::isfinite(v) && (!log || v > 0); }
  double operator()(double v) const {
    const double t = log ? std::log10(v) : v;
    return p0 + (t - lo) / (hi - lo) * (p1 - p0);
  }
};

//! The axis range: the given limits, else the data's (padded 4 %, linear; decades, log).
void axis_range(const ChartAxis& a, std::vector<double> values, double* lo, double* hi) {
  double mn = INFINITY, mx = -INFINITY;
  for (double v : values)
    if (std::isfinite(v) && (!a.log || v > 0)) mn = std::min(mn, v), mx = std::max(mx, v);
  if (!std::isfinite(mn)) mn = a.log ? 1 : 0, mx = a.log ? 10 : 1;
  if (a.log) {
    mn = std::log10(mn), mx = std::log10(mx);
    if (mx - mn < 1e-9) mn -= 0.5, mx += 0.5;
  } else {
    if (mx - mn < 1e-12 * std::max(1.0, std::abs(mx))) mn -= 0.5 * std::max(1.0, std::abs(mn)), mx += 0.5 * std::max(1.0, std::abs(mx));
    const double pad = 0.04 * (mx - mn);
    mn -= pad, mx += pad;
  }
  if (std::isfinite(a.lo)) mn = a.log ? std::log10(a.lo) : a.lo;
  if (std::isfinite(a.hi)) mx = a.log ? std::log10(a.hi) : a.hi;
  *lo = mn, *hi = mx;
}

//! Polyline(s) of one series, at most ~2 points per horizontal pixel (min and max of each
//! pixel column kept, so noise and spikes stay visible).
std::string series_path(const ChartSeries& s, const Scale& sx, const Scale& sy) {
  std::string d;
  bool pen_down = false;
  double col = NAN, cmin = 0, cmax = 0, cx = 0;
  auto flush = [&]() {
    if (std::isnan(col)) return;
    d += (pen_down ? " L" : " M") + px(cx) + "," + px(cmin);
    pen_down = true;
    if (cmax != cmin) d += " L" + px(cx) + "," + px(cmax);
    col = NAN;
  };
  for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
    if (!sx.valid(s.x[k]) || !sy.valid(s.y[k])) {
      flush();
      pen_down = false;
      continue;
    }
    const double X = sx(s.x[k]);
    const double Y = std::clamp(sy(s.y[k]), -1e4, 1e4);
    const double c = std::floor(X * 2.0);
    if (c != col) {
      flush();
      col = c, cx = X, cmin = cmax = Y;
    } else {
      cmin = std::min(cmin, Y), cmax = std::max(cmax, Y);
    }
  }
  flush();
  if (d.empty()) return "";
  return "<path d=\"" + d.substr(1) + "\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"" + px(s.width) +
         "\"" + (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + " stroke-linejoin=\"round\"/>\n";
}

//! Frame, grid, ticks and axis labels of a plot area.
std::string axes_svg(const ChartAxis& ax, const ChartAxis& ay, const Scale& sx, const Scale& sy, double W, double H) {
  std::string s;
  const double x0 = sx.p0, x1 = sx.p1, y0 = sy.p0, y1 = sy.p1;  // y0 bottom, y1 top
  s += "<rect x=\"" + px(x0) + "\" y=\"" + px(y1) + "\" width=\"" + px(x1 - x0) + "\" height=\"" + px(y0 - y1) +
       "\" fill=\"#ffffff\" stroke=\"#444444\"/>\n";
  const auto tx = chart_ticks(ax.log ? std::pow(10.0, sx.lo) : sx.lo, ax.log ? std::pow(10.0, sx.hi) : sx.hi, ax.log);
  for (double t : tx) {
    const double X = sx(t);
    s += "<line x1=\"" + px(X) + "\" y1=\"" + px(y0) + "\" x2=\"" + px(X) + "\" y2=\"" + px(y1) +
         "\" class=\"grid\"/>\n<text x=\"" + px(X) + "\" y=\"" + px(y0 + 15) + "\" text-anchor=\"middle\">" +
         xml_escape(tick_text(t, ax.log)) + "</text>\n";
  }
  const auto ty = chart_ticks(ay.log ? std::pow(10.0, sy.lo) : sy.lo, ay.log ? std::pow(10.0, sy.hi) : sy.hi, ay.log, 5);
  for (double t : ty) {
    const double Y = sy(t);
    s += "<line x1=\"" + px(x0) + "\" y1=\"" + px(Y) + "\" x2=\"" + px(x1) + "\" y2=\"" + px(Y) +
         "\" class=\"grid\"/>\n<text x=\"" + px(x0 - 5) + "\" y=\"" + px(Y + 4) + "\" text-anchor=\"end\">" +
         xml_escape(tick_text(t, ay.log)) + "</text>\n";
  }
  s += "<text x=\"" + px((x0 + x1) / 2) + "\" y=\"" + px(H - 8) + "\" text-anchor=\"middle\" class=\"axis\">" +
       xml_escape(axis_text(ax)) + "</text>\n";
  s += "<text x=\"14\" y=\"" + px((y0 + y1) / 2) + "\" text-anchor=\"middle\" class=\"axis\" transform=\"rotate(-90 14 " +
       px((y0 + y1) / 2) + ")\">" + xml_escape(axis_text(ay)) + "</text>\n";
  (void)W;
  return s;
}

std::string svg_open(const std::string& id, const std::string& title, int W, int H) {
  std::string s = "<svg class=\"chart\" viewBox=\"0 0 " + std::to_string(W) + " " +
                  std::to_string(H) + "\" width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(H) +
                  "\" role=\"img\"" + (id.empty() ? "" : " id=\"" + xml_escape(id) + "\"") + ">\n";
  s += "<title>" + xml_escape(title) + "</title>\n";
  s += "<text x=\"" + px(kLeft) + "\" y=\"18\" class=\"title\">" + xml_escape(title) + "</text>\n";
  return s;
}

//! Legend entries in one row along the top of the plot area, right-aligned.
std::string legend_svg(const std::vector<std::pair<std::string, std::string>>& items, double right, double y) {
  std::string s;
  double x = right;
  for (auto it = items.rbegin(); it != items.rend(); ++it) {
    const double w = 7.0 * static_cast<double>(it->first.size()) + 30;
    x -= w;
    s += "<line x1=\"" + px(x) + "\" y1=\"" + px(y - 4) + "\" x2=\"" + px(x + 20) + "\" y2=\"" + px(y - 4) +
         "\" stroke=\"" + it->second + "\" stroke-width=\"3\"/>\n<text x=\"" + px(x + 24) + "\" y=\"" + px(y) + "\">" +
         xml_escape(it->first) + "</text>\n";
  }
  return s;
}

//! Colour of t in [0, 1]: a viridis-like ramp (dark blue -> green -> yellow).
std::string ramp(double t) {
  static const double c[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(c[i][0] + f * (c[i + 1][0] - c[i][0])),
                static_cast<int>(c[i][1] + f * (c[i + 1][1] - c[i][1])), static_cast<int>(c[i][2] + f * (c[i + 1][2] - c[i][2])));
  return b;
}

}  // namespace


std::vector<double> chart_ticks(double lo, double hi, bool log, int target) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  if (log) {
    if (!(lo > 0)) return t;
    const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9)), e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    const int step = std::max(1, (e1 - e0 + target) / std::max(1, target));
    for (int e = e0; e <= e1; e += step) t.push_back(std::pow(10.0, e));
    return t;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  return t;
}

std::string svg_line_chart(const LineChart& c) {
  const double W = c.width_px, H = c.height_px;
  std::vector<double> xs, ys;
  for (const auto& s : c.series) xs.insert(xs.end(), s.x.begin(), s.x.end()), ys.insert(ys.end(), s.y.begin(), s.y.end());
  for (const auto& g : c.segments) ys.push_back(g.y0), ys.push_back(g.y1);
  Scale sx, sy;
  sx.log = c.x.log, sy.log = c.y.log;
  axis_range(c.x, xs, &sx.lo, &sx.hi);
  axis_range(c.y, ys, &sy.lo, &sy.hi);
  sx.p0 = kLeft, sx.p1 = W - kRight;
  sy.p0 = H - kBottom, sy.p1 = kTop;
  std::string s = svg_open(c.id, c.title, c.width_px, c.height_px);
  s += axes_svg(c.x, c.y, sx, sy, W, H);
  const std::string clip = "clip-" + (c.id.empty() ? std::to_string(std::hash<std::string>{}(c.title) % 1000000) : c.id);
  s += "<clipPath id=\"" + xml_escape(clip) + "\"><rect x=\"" + px(sx.p0) + "\" y=\"" + px(sy.p1) + "\" width=\"" +
       px(sx.p1 - sx.p0) + "\" height=\"" + px(sy.p0 - sy.p1) + "\"/></clipPath>\n";
  s += "<g clip-path=\"url(#" + xml_escape(clip) + ")\">\n";
  for (const auto& r : c.rules) {
    const bool ok = r.vertical ? sx.valid(r.value) : sy.valid(r.value);
    if (!ok) continue;
    const double v = r.vertical ? sx(r.value) : sy(r.value);
    s += r.vertical ? "<line x1=\"" + px(v) + "\" y1=\"" + px(sy.p0) + "\" x2=\"" + px(v) + "\" y2=\"" + px(sy.p1) + "\""
                    : "<line x1=\"" + px(sx.p0) + "\" y1=\"" + px(v) + "\" x2=\"" + px(sx.p1) + "\" y2=\"" + px(v) + "\"";
    s += " stroke=\"" + r.color + "\" stroke-dasharray=\"4 3\"/>\n";
    if (!r.label.empty())
      s += r.vertical ? "<text x=\"" + px(v + 3) + "\" y=\"" + px(sy.p1 + 12) + "\" class=\"note\">" + xml_escape(r.label) + "</text>\n"
                      : "<text x=\"" + px(sx.p0 + 4) + "\" y=\"" + px(v - 3) + "\" class=\"note\">" + xml_escape(r.label) + "</text>\n";
  }
  for (const auto& sr : c.series) s += series_path(sr, sx, sy);
  s += "</g>\n";
  for (const auto& g : c.segments) {
    if (!sx.valid(g.x0) || !sx.valid(g.x1) || !sy.valid(g.y0) || !sy.valid(g.y1)) continue;
    s += "<line x1=\"" + px(sx(g.x0)) + "\" y1=\"" + px(sy(g.y0)) + "\" x2=\"" + px(sx(g.x1)) + "\" y2=\"" + px(sy(g.y1)) +
         "\" stroke=\"" + g.color + "\" stroke-width=\"3\"/>\n";
    s += "<text x=\"" + px(sx(g.x1) + 6) + "\" y=\"" + px((sy(g.y0) + sy(g.y1)) / 2 + 4) + "\" class=\"mark\" fill=\"" +
         g.color + "\">" + xml_escape(g.label) + "</text>\n";
  }
  for (const auto& p : c.points) {
    if (!sx.valid(p.x) || !sy.valid(p.y)) continue;
    s += "<circle cx=\"" + px(sx(p.x)) + "\" cy=\"" + px(sy(p.y)) + "\" r=\"4.5\" fill=\"" + p.color + "\"/>\n";
    s += "<text x=\"" + px(sx(p.x) + 7) + "\" y=\"" + px(sy(p.y) - 7) + "\" class=\"mark\" fill=\"" + p.color + "\">" +
         xml_escape(p.label) + "</text>\n";
  }
  std::vector<std::pair<std::string, std::string>> items;
  for (const auto& sr : c.series)
    if (!sr.label.empty()) items.emplace_back(sr.label, sr.color);
  s += legend_svg(items, sx.p1, kTop - 8);
  return s + "</svg>\n";
}

std::string svg_heat_map(const HeatMap& m) {
  const double W = m.width_px, H = m.height_px;
  const size_t nx = m.xs.size(), ny = m.ys.size();
  Scale sx, sy;
  sx.log = sy.log = true;
  ChartAxis ax = m.x, ay = m.y;
  ax.log = ay.log = true;
  if (nx >= 2) ax.lo = m.xs.front(), ax.hi = m.xs.back();
  if (ny >= 2) ay.lo = m.ys.front(), ay.hi = m.ys.back();
  axis_range(ax, m.xs, &sx.lo, &sx.hi);
  axis_range(ay, m.ys, &sy.lo, &sy.hi);
  const double bar = 90;  // colour bar column
  sx.p0 = kLeft, sx.p1 = W - kRight - bar;
  sy.p0 = H - kBottom, sy.p1 = kTop;
  std::string s = svg_open(m.id, m.title, m.width_px, m.height_px);
  s += axes_svg(ax, ay, sx, sy, W, H);
  double vmin = INFINITY, vmax = -INFINITY;
  for (size_t k = 0; k < m.values.size(); ++k)
    if ((k >= m.mask.size() || m.mask[k]) && std::isfinite(m.values[k])) vmin = std::min(vmin, m.values[k]), vmax = std::max(vmax, m.values[k]);
  const bool any = std::isfinite(vmin);
  if (any && vmax - vmin < 1e-12) vmax = vmin + 1;
  // Cell edges half-way (in log) between grid points; runs of equal colour in a row merged.
  auto edge = [](const std::vector<double>& v, size_t i) {
    if (v.size() < 2) return i == 0 ? v[0] / 3.0 : v[0] * 3.0;
    if (i == 0) return v[0];
    if (i == v.size()) return v.back();
    return std::sqrt(v[i - 1] * v[i]);
  };
  s += "<g shape-rendering=\"crispEdges\">\n";
  for (size_t j = 0; j < ny; ++j) {
    const double ya = sy(edge(m.ys, j + 1)), yb = sy(edge(m.ys, j));
    size_t i = 0;
    while (i < nx) {
      const size_t k = j * nx + i;
      const bool shown = (k >= m.mask.size() || m.mask[k]) && k < m.values.size() && std::isfinite(m.values[k]);
      const std::string col = shown && any ? ramp(std::round(16 * (m.values[k] - vmin) / (vmax - vmin)) / 16) : "#e6e6e6";
      size_t e = i + 1;
      while (e < nx) {
        const size_t q = j * nx + e;
        const bool sh = (q >= m.mask.size() || m.mask[q]) && q < m.values.size() && std::isfinite(m.values[q]);
        const std::string cq = sh && any ? ramp(std::round(16 * (m.values[q] - vmin) / (vmax - vmin)) / 16) : "#e6e6e6";
        if (cq != col) break;
        ++e;
      }
      const double xa = sx(edge(m.xs, i)), xb = sx(edge(m.xs, e));
      s += "<rect x=\"" + px(xa) + "\" y=\"" + px(ya) + "\" width=\"" + px(xb - xa + 0.3) + "\" height=\"" +
           px(yb - ya + 0.3) + "\" fill=\"" + col + "\"/>\n";
      i = e;
    }
  }
  s += "</g>\n";
  for (const auto& b : m.boundary)
    if (sx.valid(b[0]) && sy.valid(b[1])) s += "<circle cx=\"" + px(sx(b[0])) + "\" cy=\"" + px(sy(b[1])) + "\" r=\"1.2\" fill=\"#000000\"/>\n";
  if (m.has_marker && sx.valid(m.marker.x) && sy.valid(m.marker.y)) {
    const double X = sx(m.marker.x), Y = sy(m.marker.y);
    s += "<circle cx=\"" + px(X) + "\" cy=\"" + px(Y) + "\" r=\"7\" fill=\"none\" stroke=\"#ffffff\" stroke-width=\"4\"/>\n";
    s += "<circle cx=\"" + px(X) + "\" cy=\"" + px(Y) + "\" r=\"7\" fill=\"none\" stroke=\"" + m.marker.color + "\" stroke-width=\"2.5\"/>\n";
    const bool right = X < (sx.p0 + sx.p1) / 2;
    s += "<text x=\"" + px(right ? X + 11 : X - 11) + "\" y=\"" + px(Y - 9) + "\" class=\"mark halo\" text-anchor=\"" +
         (right ? "start" : "end") + "\">" + xml_escape(m.marker.label) + "</text>\n";
  }
  // Colour bar with its range, then the key of the excluded cells and the boundary.
  const double bx = sx.p1 + 22, bh = sy.p0 - sy.p1;
  for (int q = 0; q < 16; ++q) {
    s += "<rect x=\"" + px(bx) + "\" y=\"" + px(sy.p1 + bh * (15 - q) / 16.0) + "\" width=\"14\" height=\"" + px(bh / 16.0 + 0.3) +
         "\" fill=\"" + ramp(q / 15.0) + "\"/>\n";
  }
  if (any) {
    s += "<text x=\"" + px(bx + 18) + "\" y=\"" + px(sy.p1 + 8) + "\">" + xml_escape(format_number(vmax, 3)) + "</text>\n";
    s += "<text x=\"" + px(bx + 18) + "\" y=\"" + px(sy.p0) + "\">" + xml_escape(format_number(vmin, 3)) + "</text>\n";
  }
  s += "<text x=\"" + px(bx + 7) + "\" y=\"" + px(sy.p1 - 8) + "\" text-anchor=\"middle\" class=\"note\">" +
       xml_escape(m.value_label) + "</text>\n";
  s += "<rect x=\"" + px(kLeft) + "\" y=\"" + px(kTop - 20) + "\" width=\"14\" height=\"10\" fill=\"#e6e6e6\" stroke=\"#999999\"/>\n";
  s += "<text x=\"" + px(kLeft + 18) + "\" y=\"" + px(kTop - 11) + "\">" + xml_escape(m.excluded_label) + "</text>\n";
  s += "<circle cx=\"" + px(kLeft + 110) + "\" cy=\"" + px(kTop - 15) + "\" r=\"2\" fill=\"#000000\"/>\n";
  s += "<text x=\"" + px(kLeft + 116) + "\" y=\"" + px(kTop - 11) + "\">" + xml_escape(m.boundary_label) + "</text>\n";
  if (m.has_marker) {
    s += "<circle cx=\"" + px(kLeft + 260) + "\" cy=\"" + px(kTop - 15) + "\" r=\"5\" fill=\"none\" stroke=\"" + m.marker.color +
         "\" stroke-width=\"2\"/>\n<text x=\"" + px(kLeft + 270) + "\" y=\"" + px(kTop - 11) + "\">optimum</text>\n";
  }
  return s + "</svg>\n";
}

}  // namespace jointdyn::io
