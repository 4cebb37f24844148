#pragma once
// Static HTML and SVG from the API's JSON documents: the one renderer of ClearRig's figures and
// tables. `clearance report` (web/report.h) prints it into a self-contained file, and the
// dashboard fetches the same fragments from the API's `view` endpoints (docs/api.md "Views"),
// so the report and the live page never draw a figure two ways. Pure functions of their
// arguments; every text that comes from the database is escaped here.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace clearrig::web::render {

/// Member `key` of `j`, or a null value when `j` is not an object or has no such member (the
/// documents rendered here may hold whatever a method or the rig stored: no lookup may throw
/// or index past the end).
const nlohmann::json& At(const nlohmann::json& j, const char* key);
/// Element `k` of `j`, or null when `j` is not an array or is shorter.
const nlohmann::json& Idx(const nlohmann::json& j, std::size_t k);
/// `v` as a double; NaN when it is not a number.
double D(const nlohmann::json& v);
/// Member `key` of `j` as a double: D(At(j, key)).
inline double Num(const nlohmann::json& j, const char* key) { return D(At(j, key)); }
/// Member `key` of `j` as text: a string as it is, "" when missing or null, any other value
/// as its JSON text (never throws, unlike json::value with a typed default).
std::string S(const nlohmann::json& j, const char* key);
/// Member `key` of `j` when it is a boolean, else `fallback`.
bool B(const nlohmann::json& j, const char* key, bool fallback = false);
/// Member `key` of `j` as an integer when it is a number, else `fallback`.
std::int64_t I(const nlohmann::json& j, const char* key, std::int64_t fallback = 0);

/// `text` with &, <, >, " and ' escaped for HTML text and attribute values.
std::string Esc(std::string_view text);

/// A number as the dashboard prints it: up to `digits` significant digits, exponent notation
/// below 1e-3 and from 1e5 on, "–" for null or a non-number.
std::string Fmt(const nlohmann::json& value, int digits = 4);
/// The same for a double (non-finite prints as "–").
std::string Fmt(double value, int digits = 4);

/// The fill colour of a margin on the diverging scale of the maps: red shades below 0, green
/// shades from 0 on, darker with |margin| / `scale` (clipped at 1). `scale` > 0.
std::string MarginColour(double margin, double scale);

/// One curve of a line plot: points with non-finite coordinates (or <= 0 on a log axis) are
/// skipped, so a null in the stored curve leaves a gap.
struct Series {
  std::string label;          ///< legend text
  std::vector<double> x, y;   ///< coordinates, same length
  std::string colour;         ///< stroke colour; "" = next of the palette
  std::string dash;           ///< SVG stroke-dasharray, "" = solid
  double width = 1.8;         ///< stroke width in px
  bool dots = false;          ///< also draw a dot (with a <title>) at every point
  std::vector<double> band_lo, band_hi;  ///< optional confidence band (same length as x)
};

/// Axes and size of a line plot.
struct PlotSpec {
  int width = 460;            ///< px
  int height = 300;           ///< px
  bool log_x = false;         ///< log10 x axis
  bool log_y = false;         ///< log10 y axis
  std::string x_label, y_label;
  std::string css_class;      ///< extra class of the <svg> (e.g. "mu", "trace")
  std::vector<std::pair<std::string, std::string>> data;  ///< data-* attributes (name without "data-")
  std::optional<double> h_line;  ///< a dashed horizontal reference line (e.g. 1 for mu)
  std::optional<std::pair<double, double>> y_range;  ///< fixed y range instead of the data's
};

/// A line plot with ticks, grid, axis labels and an inline legend below it (an <svg> followed by
/// a legend <div>, wrapped in one <figure>).
std::string LinePlot(const PlotSpec& spec, const std::vector<Series>& series);

/// How a clearance map is drawn.
struct MapStyle {
  int width = 460, height = 380;
  std::string criterion;      ///< the criterion the map's labels and margins belong to ("" = all)
  bool nominal_as_point = false;  ///< draw each item as a point marker (the nominal stage)
  std::optional<std::pair<double, double>> nominal;  ///< a cross at the nominal point (x, y)
  std::int64_t stage_id = 0;  ///< the stage the map belongs to (data-stage)
};

/// The map document of GET .../map (kind boxes, cells or points) as an <svg>: each item filled
/// green when cleared, red when not, the shade by |margin| (MarginColour, scale = the largest
/// |margin| drawn),
/// undetermined boxes hatched grey, an item without a margin filled by its label alone; a
/// <title> per item (index, label, ranges, margin) is the tooltip. Followed by the colour bar
/// and the label counts. The svg carries data-kind, data-box-count (items drawn), data-total
/// data-criterion and data-stage.
std::string MapFigure(const nlohmann::json& map, const MapStyle& style);

/// An HTML table. `header` cells are text (escaped); each row cell is HTML already (callers
/// escape text with Esc). `css_class` goes on the <table>.
std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows, const std::string& css_class);

/// Colour number `k` of the plot palette.
const std::string& Palette(std::size_t k);

}  // namespace clearrig::web::render
