#include "web/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace clearrig::web::render {
namespace {

using nlohmann::json;

std::string Px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

// Linear (or log10) axis from data range to pixels, with "nice" ticks (1-2-5 steps).
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;       // in transformed units
  double px0 = 0, px1 = 1;     // pixel positions of lo and hi

  double T(double v) const { return log ? std::log10(v) : v; }
  double operator()(double v) const { return px0 + (T(v) - lo) / (hi - lo) * (px1 - px0); }
  bool Drawable(double v) const { return std::isfinite(v) && (!log || v > 0); }

  std::vector<double> Ticks() const {
    std::vector<double> out;
    if (log) {
      for (double e = std::ceil(lo); e <= std::floor(hi) && out.size() < 20; e += 1) out.push_back(std::pow(10.0, e));
      if (out.empty()) out = {std::pow(10.0, lo), std::pow(10.0, hi)};
      return out;
    }
    const double span = hi - lo;
    const double step0 = std::pow(10.0, std::floor(std::log10(span / 5)));
    double s = step0;
    for (double k : {1.0, 2.0, 5.0, 10.0})
      if (span / (k * step0) <= 6) {
        s = k * step0;
        break;
      }
    for (double v = std::ceil(lo / s) * s; v <= hi + 1e-12 * std::abs(hi) && out.size() < 20; v += s)
      out.push_back(std::abs(v) < 1e-12 * s ? 0.0 : v);
    return out;
  }
};

Axis MakeAxis(bool log, std::vector<double> values, double px0, double px1) {
  Axis a;
  a.log = log;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v) && (!log || v > 0)) {
      lo = std::min(lo, a.T(v));
      hi = std::max(hi, a.T(v));
    }
  if (!std::isfinite(lo)) {
    lo = log ? -1 : 0;
    hi = log ? 1 : 1;
  }
  if (!(hi > lo)) {
    const double pad = lo == 0 ? 0.5 : 0.05 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  a.lo = lo;
  a.hi = hi;
  a.px0 = px0;
  a.px1 = px1;
  return a;
}

struct Margins {
  double l = 56, r = 12, t = 10, b = 36;
};

// Grid, ticks, frame and labels of a plot; appended to `svg`.
void DrawFrame(std::string& svg, const Axis& X, const Axis& Y, int w, int h, const Margins& m,
               const std::string& xlabel, const std::string& ylabel) {
  for (double v : X.Ticks()) {
    const std::string x = Px(X(v));
    svg += "<line class=\"grid\" x1=\"" + x + "\" x2=\"" + x + "\" y1=\"" + Px(m.t) + "\" y2=\"" + Px(h - m.b) + "\"/>";
    svg += "<text x=\"" + x + "\" y=\"" + Px(h - m.b + 14) + "\" text-anchor=\"middle\">" + Fmt(v, 3) + "</text>";
  }
  for (double v : Y.Ticks()) {
    const std::string y = Px(Y(v));
    svg += "<line class=\"grid\" x1=\"" + Px(m.l) + "\" x2=\"" + Px(w - m.r) + "\" y1=\"" + y + "\" y2=\"" + y + "\"/>";
    svg += "<text x=\"" + Px(m.l - 4) + "\" y=\"" + Px(Y(v) + 4) + "\" text-anchor=\"end\">" + Fmt(v, 3) + "</text>";
  }
  svg += "<rect class=\"axis\" x=\"" + Px(m.l) + "\" y=\"" + Px(m.t) + "\" width=\"" + Px(w - m.l - m.r) +
         "\" height=\"" + Px(h - m.t - m.b) + "\"/>";
  svg += "<text x=\"" + Px((m.l + w - m.r) / 2) + "\" y=\"" + Px(h - 4) + "\" text-anchor=\"middle\">" + Esc(xlabel) + "</text>";
  const std::string cy = Px((m.t + h - m.b) / 2);
  svg += "<text x=\"12\" y=\"" + cy + "\" text-anchor=\"middle\" transform=\"rotate(-90 12 " + cy + ")\">" +
         Esc(ylabel) + "</text>";
}

std::string SvgOpen(const std::string& cls, int w, int h,
                    const std::vector<std::pair<std::string, std::string>>& data) {
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot" + (cls.empty() ? "" : " " + Esc(cls)) +
                  "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) + "\" width=\"" +
                  std::to_string(w) + "\" height=\"" + std::to_string(h) + "\"";
  for (const auto& [k, v] : data) s += " data-" + Esc(k) + "=\"" + Esc(v) + "\"";
  return s + ">";
}


// Mixes two #rrggbb colours, t in [0, 1].
std::string Mix(unsigned a, unsigned b, double t) {
  auto ch = [&](int shift) {
    const double ca = (a >> shift) & 0xff, cb = (b >> shift) & 0xff;
    return static_cast<unsigned>(std::lround(ca + (cb - ca) * t));
  };
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", ch(16), ch(8), ch(0));
  return buf;
}

}  // namespace

const json& At(const json& j, const char* key) {
  static const json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

const json& Idx(const json& j, std::size_t k) {
  static const json kNull;
  return j.is_array() && k < j.size() ? j[k] : kNull;
}

double D(const json& v) { return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

std::string S(const json& j, const char* key) {
  const json& v = At(j, key);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "";
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool B(const json& j, const char* key, bool fallback) {
  const json& v = At(j, key);
  return v.is_boolean() ? v.get<bool>() : fallback;
}

std::int64_t I(const json& j, const char* key, std::int64_t fallback) {
  const json& v = At(j, key);
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number() && std::isfinite(v.get<double>()) && std::abs(v.get<double>()) < 9e18)
    return static_cast<std::int64_t>(v.get<double>());
  return fallback;
}

std::string Esc(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

std::string Fmt(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buf[40];
  if (v != 0 && (std::abs(v) < 1e-3 || std::abs(v) >= 1e5)) {
    std::snprintf(buf, sizeof(buf), "%.2e", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  }
  return buf;
}

std::string Fmt(const json& value, int digits) {
  if (value.is_number()) return Fmt(value.get<double>(), digits);
  if (value.is_string()) return Esc(value.get<std::string>());
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  return "–";
}

std::string MarginColour(double margin, double scale) {
  const double t = std::min(1.0, std::abs(margin) / (scale > 0 ? scale : 1.0));
  // Light to dark: reds for negative margins (not cleared), greens from 0 on (cleared).
  return margin < 0 ? Mix(0xf4b6ae, 0x9e1b16, t) : Mix(0xc7e9c0, 0x1b6e35, t);
}

const std::string& Palette(std::size_t k) {
  static const std::vector<std::string> kColours = {"#2d5fa8", "#d0342c", "#2e9d4f", "#8e44ad",
                                                    "#e67e22", "#16a085", "#7f8c8d"};
  return kColours[k % kColours.size()];
}

std::string LinePlot(const PlotSpec& spec, const std::vector<Series>& series) {
  const Margins m;
  std::vector<double> xs, ys;
  for (const Series& s : series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    ys.insert(ys.end(), s.band_lo.begin(), s.band_lo.end());
    ys.insert(ys.end(), s.band_hi.begin(), s.band_hi.end());
  }
  if (spec.h_line) ys.push_back(*spec.h_line);
  if (spec.y_range) ys = {spec.y_range->first, spec.y_range->second};
  const Axis X = MakeAxis(spec.log_x, xs, m.l, spec.width - m.r);
  const Axis Y = MakeAxis(spec.log_y, ys, spec.height - m.b, m.t);
  auto data = spec.data;
  data.emplace_back("curve-count", std::to_string(series.size()));
  std::string svg = SvgOpen(spec.css_class, spec.width, spec.height, data);
  DrawFrame(svg, X, Y, spec.width, spec.height, m, spec.x_label, spec.y_label);
  const double ylo = std::min(Y.px0, Y.px1), yhi = std::max(Y.px0, Y.px1);
  auto clampY = [&](double p) { return std::clamp(p, ylo, yhi); };
  if (spec.h_line && Y.Drawable(*spec.h_line) && Y.T(*spec.h_line) >= Y.lo && Y.T(*spec.h_line) <= Y.hi)
    svg += "<line class=\"ref\" x1=\"" + Px(m.l) + "\" x2=\"" + Px(spec.width - m.r) + "\" y1=\"" +
           Px(Y(*spec.h_line)) + "\" y2=\"" + Px(Y(*spec.h_line)) + "\"/>";
  std::string legend = "<div class=\"legend\">";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const std::string colour = s.colour.empty() ? Palette(k) : s.colour;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.band_lo.size() == n && s.band_hi.size() == n && n > 0) {
      std::string up, down;
      for (std::size_t i = 0; i < n; ++i) {
        if (!X.Drawable(s.x[i]) || !Y.Drawable(s.band_lo[i]) || !Y.Drawable(s.band_hi[i])) continue;
        up += (up.empty() ? "M" : "L") + Px(X(s.x[i])) + "," + Px(clampY(Y(s.band_hi[i])));
        down = "L" + Px(X(s.x[i])) + "," + Px(clampY(Y(s.band_lo[i]))) + down;
      }
      if (!up.empty()) svg += "<path class=\"band\" fill=\"" + colour + "\" d=\"" + up + down + "Z\"/>";
    }
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!X.Drawable(s.x[i]) || !Y.Drawable(s.y[i])) {
        pen = false;
        continue;
      }
      d += (pen ? "L" : "M") + Px(X(s.x[i])) + "," + Px(clampY(Y(s.y[i])));
      pen = true;
    }
    if (!d.empty()) {
      svg += "<path class=\"curve\" stroke=\"" + colour + "\" stroke-width=\"" + Px(s.width) + "\"";
      if (!s.dash.empty()) svg += " stroke-dasharray=\"" + Esc(s.dash) + "\"";
      svg += " d=\"" + d + "\"><title>" + Esc(s.label) + "</title></path>";
    }
    if (s.dots)
      for (std::size_t i = 0; i < n; ++i) {
        if (!X.Drawable(s.x[i]) || !Y.Drawable(s.y[i])) continue;
        svg += "<circle class=\"dot\" r=\"3\" fill=\"" + colour + "\" cx=\"" + Px(X(s.x[i])) + "\" cy=\"" +
               Px(clampY(Y(s.y[i]))) + "\"><title>" + Esc(s.label) + ": " + Fmt(s.x[i]) + ", " + Fmt(s.y[i]);
        if (s.band_lo.size() == n && s.band_hi.size() == n)
          svg += " [" + Fmt(s.band_lo[i]) + ", " + Fmt(s.band_hi[i]) + "]";
        svg += "</title></circle>";
      }
    // The swatch is SVG (a fill attribute), not an inline style: the server's CSP allows no
    // inline styles.
    legend += "<span><svg class=\"swatch\" width=\"10\" height=\"10\"><rect width=\"10\" height=\"10\" fill=\"" +
              colour + "\"/></svg>" + Esc(s.label) + "</span>";
  }
  svg += "</svg>";
  return "<figure class=\"plot-figure\">" + svg + legend + "</div></figure>";
}

std::string MapFigure(const json& map, const MapStyle& style) {
  const Margins m;
  const json empty = json::array();
  const json& items = map.contains("items") && At(map, "items").is_array() ? At(map, "items") : empty;
  const json& xa = map.value("x", json::object());
  const json& ya = map.value("y", json::object());
  // Axis range: the stage's parameter range joined with every drawn box (grid cells reach
  // halfway past the outer grid values).
  std::vector<double> xs = {Num(xa, "lo"), Num(xa, "hi")}, ys = {Num(ya, "lo"), Num(ya, "hi")};
  double scale = 0;
  for (const json& b : items) {
    if (b.contains("x") && At(b, "x").is_array() && !style.nominal_as_point) {
      for (const json& v : At(b, "x")) xs.push_back(v.is_number() ? v.get<double>() : NAN);
      for (const json& v : At(b, "y")) ys.push_back(v.is_number() ? v.get<double>() : NAN);
    } else {
      xs.push_back(Num(b, "x_value"));
      ys.push_back(Num(b, "y_value"));
    }
    const double mg = Num(b, "margin");
    // The scale ignores the sentinel margins of failed evaluations (-1e300: no margin).
    if (std::isfinite(mg) && std::abs(mg) < 1e100) scale = std::max(scale, std::abs(mg));
  }
  if (!(scale > 0)) scale = 1;
  const Axis X = MakeAxis(false, xs, m.l, style.width - m.r);
  const Axis Y = MakeAxis(false, ys, style.height - m.b, m.t);
  const std::string xname = S(xa, "name"), yname = S(ya, "name");
  std::string svg;  // the frame and items; the <svg> tag with the drawn count goes in front
  std::size_t drawn = 0;
  svg += "<defs><pattern id=\"hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
         "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#cfd3da\"/>"
         "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#8a919c\" stroke-width=\"2\"/></pattern></defs>";
  DrawFrame(svg, X, Y, style.width, style.height, m, xname, yname);
  svg += "<g class=\"items\">";
  for (const json& b : items) {
    const std::string label = S(b, "label");
    const double mg = Num(b, "margin");
    // Hue from the verdict (a certified box's label, a sample's pass), shade from |margin|: a
    // not-cleared box whose centre margin is positive is still drawn red.
    const double signed_margin = label == "cleared" ? std::abs(mg) : -std::abs(mg);
    std::string fill = label == "undetermined" ? "url(#hatch)"
                       : std::isfinite(mg)     ? MarginColour(signed_margin, scale)
                       : label == "cleared"    ? "#2e9d4f"
                                               : "#d0342c";
    std::string title = "#" + std::to_string(I(b, "index")) + " " + Esc(label);
    const bool box = b.contains("x") && At(b, "x").is_array() && At(b, "x").size() == 2 && !style.nominal_as_point;
    if (box) {
      const double bx0 = Idx(At(b, "x"), 0).is_number() ? Idx(At(b, "x"), 0).get<double>() : NAN;
      const double bx1 = Idx(At(b, "x"), 1).is_number() ? Idx(At(b, "x"), 1).get<double>() : NAN;
      const double by0 = Idx(At(b, "y"), 0).is_number() ? Idx(At(b, "y"), 0).get<double>() : NAN;
      const double by1 = Idx(At(b, "y"), 1).is_number() ? Idx(At(b, "y"), 1).get<double>() : NAN;
      if (!std::isfinite(bx0 + bx1 + by0 + by1)) continue;
      title += "\n" + Esc(xname) + " in [" + Fmt(bx0) + ", " + Fmt(bx1) + "]\n" + Esc(yname) + " in [" + Fmt(by0) +
               ", " + Fmt(by1) + "]";
      title += "\nmargin " + Fmt(mg);
      if (b.contains("depth")) title += "\ndepth " + Fmt(At(b, "depth")) + ", fit error " + Fmt(b.value("fit_error", json()));
      ++drawn;
      svg += "<rect class=\"box " + Esc(label) + "\" fill=\"" + fill + "\" x=\"" + Px(X(bx0)) + "\" y=\"" + Px(Y(by1)) +
             "\" width=\"" + Px(std::max(0.5, X(bx1) - X(bx0))) + "\" height=\"" + Px(std::max(0.5, Y(by0) - Y(by1))) +
             "\"><title>" + title + "</title></rect>";
    } else {
      const double xv = Num(b, "x_value"), yv = Num(b, "y_value");
      if (!std::isfinite(xv) || !std::isfinite(yv)) continue;
      title += "\n" + Esc(xname) + " = " + Fmt(xv) + "\n" + Esc(yname) + " = " + Fmt(yv) + "\nmargin " + Fmt(mg);
      ++drawn;
      svg += "<circle class=\"pt " + Esc(label) + "\" fill=\"" + fill + "\" r=\"" +
             (style.nominal_as_point ? "7" : "3") + "\" cx=\"" + Px(X(xv)) + "\" cy=\"" + Px(Y(yv)) + "\"><title>" +
             title + "</title></circle>";
    }
  }
  svg += "</g>";
  if (style.nominal && std::isfinite(style.nominal->first) && std::isfinite(style.nominal->second)) {
    const double cx = X(style.nominal->first), cy = Y(style.nominal->second);
    svg += "<path class=\"nominal\" d=\"M" + Px(cx - 6) + "," + Px(cy) + "L" + Px(cx + 6) + "," + Px(cy) + "M" +
           Px(cx) + "," + Px(cy - 6) + "L" + Px(cx) + "," + Px(cy + 6) + "\"><title>nominal</title></path>";
  }
  svg = SvgOpen("map", style.width, style.height,
                {{"kind", S(map, "kind")},
                 {"box-count", std::to_string(drawn)},
                 {"total", std::to_string(I(map, "total"))},
                 {"criterion", style.criterion.empty() ? "all" : style.criterion},
                 {"stage", std::to_string(style.stage_id)}}) +
        svg + "</svg>";
  // Colour bar: -scale .. 0 .. +scale, and the label counts.
  std::string bar = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"colour-bar\" width=\"" +
                    std::to_string(style.width) + "\" height=\"30\" viewBox=\"0 0 " + std::to_string(style.width) +
                    " 30\">";
  const int steps = 40;
  const double bw = (style.width - m.l - m.r) / steps;
  for (int i = 0; i < steps; ++i) {
    const double v = -scale + (2 * scale) * (i + 0.5) / steps;
    bar += "<rect x=\"" + Px(m.l + i * bw) + "\" y=\"2\" width=\"" + Px(bw + 0.3) + "\" height=\"10\" fill=\"" +
           MarginColour(v, scale) + "\"/>";
  }
  bar += "<text x=\"" + Px(m.l) + "\" y=\"26\" text-anchor=\"start\">" + Fmt(-scale, 3) + "</text>";
  bar += "<text x=\"" + Px((m.l + style.width - m.r) / 2) + "\" y=\"26\" text-anchor=\"middle\">margin " +
         (style.criterion.empty() ? std::string("(all criteria)") : Esc(style.criterion)) + " 0</text>";
  bar += "<text x=\"" + Px(style.width - m.r) + "\" y=\"26\" text-anchor=\"end\">" + Fmt(scale, 3) + "</text></svg>";
  std::string legend = "<div class=\"legend\">";
  const json counts = map.value("counts", json::object());
  for (const char* k : {"cleared", "not_cleared", "undetermined"})
    if (counts.contains(k))
      legend += std::string("<span><span class=\"swatch ") + k + "\"></span>" +
                (std::string(k) == "not_cleared" ? "not cleared" : k) + " " + Fmt(counts[k]) + "</span>";
  std::string at;
  const json at_values = map.value("at", json::object());
  for (const auto& [k, v] : at_values.items()) at += (at.empty() ? "" : ", ") + Esc(k) + "=" + Fmt(v);
  legend += "</div><div class=\"muted\">" + Esc(S(map, "kind")) + ": " + std::to_string(drawn) + " of " +
            std::to_string(I(map, "total")) + " drawn" + (at.empty() ? "" : " · slice " + at) + "</div>";
  return "<figure class=\"map-figure\">" + svg + bar + legend + "</figure>";
}

std::string Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                  const std::string& css_class) {
  std::string t = "<table" + (css_class.empty() ? std::string() : " class=\"" + Esc(css_class) + "\"") + "><thead><tr>";
  for (const std::string& h : header) t += "<th>" + Esc(h) + "</th>";
  t += "</tr></thead><tbody>";
  for (const auto& row : rows) {
    t += "<tr>";
    for (const std::string& cell : row) t += "<td>" + cell + "</td>";
    t += "</tr>";
  }
  return t + "</tbody></table>";
}

}  // namespace clearrig::web::render
