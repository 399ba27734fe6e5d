#include "pgcd/geometry/svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pgcd/geometry/outline.h"

namespace pgcd::geometry {

namespace {

using P2 = Point2;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Caption lines broken after ", " so that a long witness state stays inside the picture.
std::vector<std::string> wrapped(const std::vector<std::string>& lines, std::size_t width) {
  std::vector<std::string> out;
  for (const std::string& line : lines) {
    std::string rest = line;
    while (rest.size() > width) {
      std::size_t cut = rest.rfind(", ", width);
      if (cut == std::string::npos || cut == 0) cut = width;
      else cut += 1;
      out.push_back(rest.substr(0, cut));
      rest = "    " + rest.substr(cut + (rest[cut] == ' ' ? 1 : 0));
    }
    out.push_back(rest);
  }
  return out;
}


struct View {
  int ax = 0, ay = 1;       // world axes shown horizontally and vertically
  double x0 = 0, y0 = 0;    // pixel origin of the panel
  double lo_h = 0, lo_v = 0, scale = 1;
  double size_h = 0, size_v = 0;
  P2 px(const Point3& p) const {
    return {x0 + (p[static_cast<std::size_t>(ax)] - lo_h) * scale, y0 + size_v - (p[static_cast<std::size_t>(ay)] - lo_v) * scale};
  }
};

}  // namespace

std::string render_svg(const SvgScene& scene) {
  // The extent of everything, with a margin, on one scale for both views.
  Point3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Point3 hi{-lo[0], -lo[1], -lo[2]};
  auto grow = [&](const Point3& p) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(p[i])) continue;
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  };
  for (const SvgItem& item : scene.items)
    for (const ConvexPiece& piece : item.pieces)
      for (const Point3& p : piece.points) grow(p);
  if (scene.mark) grow(*scene.mark);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(lo[i] <= hi[i])) lo[i] = hi[i] = 0;
    const double pad = std::max(0.05, 0.08 * (hi[i] - lo[i]));
    lo[i] -= pad;
    hi[i] += pad;
  }
  const double panel = 420;
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = panel / extent;
  View top{0, 1, 40, 60, lo[0], lo[1], scale, (hi[0] - lo[0]) * scale, (hi[1] - lo[1]) * scale};
  View side{0, 2, 40 + top.size_h + 60, 60, lo[0], lo[2], scale, (hi[0] - lo[0]) * scale, (hi[2] - lo[2]) * scale};
  const double width = side.x0 + side.size_h + 40;
  const double legend_y = 60 + std::max(top.size_v, side.size_v) + 40;
  const double height = legend_y + 22.0 * static_cast<double>(scene.items.size() + 2) +
                        18.0 * static_cast<double>(wrapped(scene.caption, static_cast<std::size_t>(width / 6.2)).size()) + 20;

  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt(width) + "\" height=\"" + fmt(height) +
       "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  s += "<defs><pattern id=\"hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\">"
       "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#777\" stroke-width=\"2\"/></pattern></defs>\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"40\" y=\"24\" font-size=\"15\" font-weight=\"bold\">" + escape(scene.title) + "</text>\n";
  for (const View* v : {&top, &side}) {
    const bool is_top = v == &top;
    s += "<text x=\"" + fmt(v->x0) + "\" y=\"" + fmt(v->y0 - 10) + "\">" +
         (is_top ? std::string("top view (x right, y up), metres") : std::string("side view (x right, z up), metres")) + "</text>\n";
    s += "<rect x=\"" + fmt(v->x0) + "\" y=\"" + fmt(v->y0) + "\" width=\"" + fmt(v->size_h) + "\" height=\"" + fmt(v->size_v) +
         "\" fill=\"none\" stroke=\"#bbb\"/>\n";
    // Grid lines every 0.1 m (every 0.5 m on large scenes), labelled.
    const double step = extent > 3 ? 0.5 : 0.1;
    for (double g = std::ceil(v->lo_h / step) * step; g <= v->lo_h + v->size_h / scale; g += step) {
      const double x = v->x0 + (g - v->lo_h) * scale;
      s += "<line x1=\"" + fmt(x) + "\" y1=\"" + fmt(v->y0) + "\" x2=\"" + fmt(x) + "\" y2=\"" + fmt(v->y0 + v->size_v) +
           "\" stroke=\"#eee\"/><text x=\"" + fmt(x - 8) + "\" y=\"" + fmt(v->y0 + v->size_v + 14) + "\" font-size=\"9\">" +
           fmt(std::fabs(g) < 1e-12 ? 0.0 : g) + "</text>\n";
    }
    for (double g = std::ceil(v->lo_v / step) * step; g <= v->lo_v + v->size_v / scale; g += step) {
      const double y = v->y0 + v->size_v - (g - v->lo_v) * scale;
      s += "<line x1=\"" + fmt(v->x0) + "\" y1=\"" + fmt(y) + "\" x2=\"" + fmt(v->x0 + v->size_h) + "\" y2=\"" + fmt(y) +
           "\" stroke=\"#eee\"/><text x=\"" + fmt(v->x0 - 30) + "\" y=\"" + fmt(y + 3) + "\" font-size=\"9\">" +
           fmt(std::fabs(g) < 1e-12 ? 0.0 : g) + "</text>\n";
    }
    std::size_t colour = 0;
    for (const SvgItem& item : scene.items) {
      const std::string stroke = item.obstacle ? "#555" : component_colour(colour++);
      const std::string fill = item.obstacle ? "url(#hatch)" : stroke;
      for (const ConvexPiece& piece : item.pieces) {
        std::vector<P2> pts;
        for (const Point3& p : piece.points) pts.push_back(v->px(p));
        const std::vector<P2> h = convex_outline(pts);
        if (h.empty()) continue;
        s += "<polygon points=\"";
        for (const P2& p : h) s += fmt(p[0]) + "," + fmt(p[1]) + " ";
        s += "\" fill=\"" + fill + "\" fill-opacity=\"" + (item.obstacle ? "1" : "0.18") + "\" stroke=\"" + stroke +
             "\" stroke-width=\"1.2\"/>\n";
      }
    }
    if (scene.mark) {
      const P2 m = v->px(*scene.mark);
      s += "<circle cx=\"" + fmt(m[0]) + "\" cy=\"" + fmt(m[1]) + "\" r=\"5\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>"
           "<line x1=\"" + fmt(m[0] - 8) + "\" y1=\"" + fmt(m[1]) + "\" x2=\"" + fmt(m[0] + 8) + "\" y2=\"" + fmt(m[1]) +
           "\" stroke=\"black\"/><line x1=\"" + fmt(m[0]) + "\" y1=\"" + fmt(m[1] - 8) + "\" x2=\"" + fmt(m[0]) + "\" y2=\"" +
           fmt(m[1] + 8) + "\" stroke=\"black\"/>\n";
    }
  }
  double y = legend_y;
  std::size_t colour = 0;
  for (const SvgItem& item : scene.items) {
    const std::string c = item.obstacle ? "#555" : component_colour(colour++);
    s += "<rect x=\"40\" y=\"" + fmt(y - 11) + "\" width=\"14\" height=\"14\" fill=\"" + (item.obstacle ? std::string("url(#hatch)") : c) +
         "\" fill-opacity=\"" + (item.obstacle ? "1" : "0.4") + "\" stroke=\"" + c + "\"/><text x=\"62\" y=\"" + fmt(y) + "\">" +
         escape(item.label) + "</text>\n";
    y += 22;
  }
  if (scene.mark) {
    const Point3& m = *scene.mark;
    s += "<text x=\"40\" y=\"" + fmt(y) + "\">&#8853; the witness point (" + escape(fmt(m[0]) + ", " + fmt(m[1]) + ", " + fmt(m[2])) +
         ")</text>\n";
    y += 22;
  }
  for (const std::string& line : wrapped(scene.caption, static_cast<std::size_t>(width / 6.2))) {
    s += "<text x=\"40\" y=\"" + fmt(y) + "\" font-size=\"11\">" + escape(line) + "</text>\n";
    y += 18;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace pgcd::geometry
