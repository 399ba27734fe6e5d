// The animated page of a run (html_report.h).
#include "pgcd/runtime/html_report.h"

#include "pgcd/geometry/outline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <Eigen/Dense>

#include "pgcd/frontend/model_builtins.h"
#include "pgcd/geometry/evaluator.h"

namespace pgcd::runtime {

namespace {

using frontend::ShapeKind;
using geometry::PlacedShape;
using Vec = Eigen::Vector3d;
using P2 = geometry::Point2;
using Polygon = std::vector<P2>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSameTime = 1e-9;

// A number with at most 4 decimals, trailing zeros dropped ("1.5", "-0.0312", "2").
std::string num(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

// A JSON string; '<' and '>' escaped so that the data cannot end the <script> element.
std::string js(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string html_escape(const std::string& s) {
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

// ---- shapes as convex point sets -------------------------------------------------------------------------

double scalar(const PlacedShape& s, std::size_t i) { return i < s.scalars.size() ? s.scalars[i] : 0.0; }

void circle(std::vector<Vec>& out, const PlacedShape& s, double r, double z) {
  for (int k = 0; k < HtmlRecorder::kCircleSides; ++k) {
    const double a = 2 * kPi * k / HtmlRecorder::kCircleSides;
    out.push_back(s.frame * Vec(r * std::cos(a), r * std::sin(a), z));
  }
}

// Points of a ball's surface whose projections along the world z and y axes are the ball's outlines (the
// great circles in the world planes xy and xz, and yz for good measure); with `half`, only those on the side
// z >= 0 of `s`'s frame (a half sphere's dome).
void ball_silhouettes(std::vector<Vec>& out, const PlacedShape& s, const Vec& centre, double r, bool half) {
  const Eigen::Matrix3d inv = s.frame.linear().inverse();
  for (int plane = 0; plane < 3; ++plane) {
    for (int k = 0; k < 2 * HtmlRecorder::kCircleSides; ++k) {
      const double a = kPi * k / HtmlRecorder::kCircleSides;
      Vec u = Vec::Zero();
      const int i = plane == 2 ? 1 : 0, j = plane == 0 ? 1 : 2;
      u[i] = std::cos(a);
      u[j] = std::sin(a);
      if (half && (inv * u).z() < -1e-12) continue;
      out.push_back(centre + r * u);
    }
  }
}

// The convex pieces of `s` (world points each); a shape that cannot be drawn sets `error`.
void pieces(const PlacedShape& s, std::vector<std::vector<Vec>>& out, std::string& error) {
  const char* name = frontend::shape_name(s.kind);
  auto too_few = [&](std::size_t scalars, std::size_t points) {
    if (s.scalars.size() >= scalars && s.points.size() >= points) return false;
    error = std::string(name) + " with too few arguments";
    return true;
  };
  std::vector<Vec> p;
  switch (s.kind) {
    case ShapeKind::Union:
      for (const PlacedShape& part : s.parts) pieces(part, out, error);
      return;
    case ShapeKind::Hull: {
      std::vector<std::vector<Vec>> parts;
      for (const PlacedShape& part : s.parts) pieces(part, parts, error);
      for (const Vec& q : s.points) p.push_back(s.frame * q);
      for (const auto& part : parts) p.insert(p.end(), part.begin(), part.end());
      break;
    }
    case ShapeKind::Box:
    case ShapeKind::BoxCorners: {
      if (too_few(0, 2)) return;
      const Vec& p0 = s.points[0];
      const Vec& p1 = s.points[1];
      const Vec c = s.kind == ShapeKind::Box ? p0 : Vec((p0 + p1) / 2);
      const Vec h = (s.kind == ShapeKind::Box ? Vec(p1.cwiseAbs()) : Vec((p1 - p0).cwiseAbs() / 2)) +
                    Vec(scalar(s, 0), scalar(s, 1), scalar(s, 2));
      for (int k = 0; k < 8; ++k)
        p.push_back(s.frame * (c + Vec(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z())));
      break;
    }
    case ShapeKind::HexPrism: {
      if (too_few(3, 0)) return;
      const double d1 = s.scalars[0], d2 = s.scalars[1], h = s.scalars[2];
      std::array<Vec, 6> n;
      std::array<double, 6> b{};
      for (int k = 0; k < 6; ++k) {
        n[k] = Vec(std::cos(k * kPi / 3), std::sin(k * kPi / 3), 0);
        b[k] = k % 2 == 0 ? d2 : d1;
      }
      const double tol = 1e-12 * (1 + std::max(std::fabs(d1), std::fabs(d2)));
      for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j) {
          Eigen::Matrix2d a;
          a << n[i].x(), n[i].y(), n[j].x(), n[j].y();
          if (std::fabs(a.determinant()) < 1e-9) continue;
          const Eigen::Vector2d x = a.inverse() * Eigen::Vector2d(b[i], b[j]);
          const Vec c(x.x(), x.y(), 0);
          bool inside = true;
          for (int k = 0; k < 6; ++k) inside = inside && n[k].dot(c) <= b[k] + tol;
          if (!inside) continue;
          p.push_back(s.frame * c);
          p.push_back(s.frame * Vec(c.x(), c.y(), h));
        }
      break;
    }
    case ShapeKind::Prism: {
      if (too_few(1, 3)) return;
      for (const Vec& q : s.points) {
        p.push_back(s.frame * Vec(q.x(), q.y(), 0));
        p.push_back(s.frame * Vec(q.x(), q.y(), s.scalars[0]));
      }
      break;
    }
    case ShapeKind::Sphere:
    case ShapeKind::Capsule: {
      if (too_few(s.kind == ShapeKind::Sphere ? 1 : 2, 0)) return;
      ball_silhouettes(p, s, s.frame * Vec::Zero(), s.scalars[0], false);
      if (s.kind == ShapeKind::Capsule) ball_silhouettes(p, s, s.frame * Vec(0, 0, s.scalars[1]), s.scalars[0], false);
      break;
    }
    case ShapeKind::Cylinder: {
      if (too_few(2, 0)) return;
      const double e = scalar(s, 2);
      circle(p, s, s.scalars[0] + e, -e);
      circle(p, s, s.scalars[0] + e, s.scalars[1] + e);
      break;
    }
    case ShapeKind::HalfSphere: {
      if (too_few(1, 0)) return;
      circle(p, s, s.scalars[0], 0);
      ball_silhouettes(p, s, s.frame * Vec::Zero(), s.scalars[0], true);
      break;
    }
    case ShapeKind::Ring:
    case ShapeKind::Sector: {
      if (too_few(s.kind == ShapeKind::Ring ? 3 : 5, 0)) return;
      const double r1 = s.scalars[0], r2 = s.scalars[1], h = s.scalars[2];
      double lo = 0, hi = 2 * kPi;
      if (s.kind == ShapeKind::Sector) {
        lo = std::min(s.scalars[3], s.scalars[4]);
        hi = std::min(std::max(s.scalars[3], s.scalars[4]), lo + 2 * kPi);
      }
      const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / (2 * kPi / HtmlRecorder::kCircleSides) - 1e-9)));
      for (int k = 0; k < n; ++k) {
        const double a0 = lo + (hi - lo) * k / n, a1 = lo + (hi - lo) * (k + 1) / n;
        std::vector<Vec> q;
        for (const double z : {0.0, h})
          for (const double a : {a0, a1})
            for (const double r : {r1, r2}) q.push_back(s.frame * Vec(r * std::cos(a), r * std::sin(a), z));
        out.push_back(std::move(q));
      }
      return;
    }
  }
  if (p.empty()) {
    if (error.empty()) error = std::string("an empty ") + name;
    return;
  }
  out.push_back(std::move(p));
}

// ---- the two views of one component at one sample -------------------------------------------------------

struct Views {
  std::vector<Polygon> top, side;  // rounded to 4 decimals
  std::string error;               // not drawn, and why
};

P2 rounded(double a, double b) {
  auto r = [](double v) { return std::round(v * 1e4) / 1e4; };
  return {r(a), r(b)};
}

Views project(const std::optional<PlacedShape>& shape, std::string error) {
  Views v;
  if (!shape) {
    v.error = std::move(error);
    return v;
  }
  std::vector<std::vector<Vec>> ps;
  pieces(*shape, ps, v.error);
  for (const auto& piece : ps) {
    Polygon top, side;
    bool finite = true;
    for (const Vec& q : piece) {
      finite = finite && q.allFinite();
      top.push_back(rounded(q.x(), q.y()));
      side.push_back(rounded(q.x(), q.z()));
    }
    if (!finite) {
      v.error = std::string("a non-finite coordinate in ") + frontend::shape_name(shape->kind);
      continue;
    }
    v.top.push_back(geometry::convex_outline(std::move(top)));
    v.side.push_back(geometry::convex_outline(std::move(side)));
  }
  return v;
}

std::string polygons_json(const std::vector<Polygon>& ps) {
  std::string s = "[";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (i) s += ",";
    s += "[";
    for (std::size_t k = 0; k < ps[i].size(); ++k) {
      if (k) s += ',';
      s += num(ps[i][k][0]);
      s += ',';
      s += num(ps[i][k][1]);
    }
    s += "]";
  }
  return s + "]";
}

std::string views_json(const Views& v) { return "[" + polygons_json(v.top) + "," + polygons_json(v.side) + "]"; }

struct Component {
  std::string name, label, colour;
  bool obstacle = false;
  const frontend::ResolvedProcess* process = nullptr;
  const frontend::ObstacleDecl* decl = nullptr;
};

std::vector<Component> components(const frontend::ModelInfo& info) {
  std::vector<Component> out;
  std::size_t colour = 0;
  for (const frontend::ResolvedProcess& p : info.processes) {
    if (!p.type->own) continue;
    Component c;
    c.name = p.decl->name.text;
    c.label = c.name + " (own footprint)";
    c.colour = geometry::component_colour(colour++);
    c.process = &p;
    out.push_back(std::move(c));
  }
  for (const frontend::ObstacleDecl* o : info.obstacles) {
    Component c;
    c.name = o->name.text;
    c.label = "obstacle " + c.name;
    c.colour = "#555";
    c.obstacle = true;
    c.decl = o;
    out.push_back(std::move(c));
  }
  return out;
}

// The component placed as the monitor places it (monitor.cpp): the own footprint in its process's context,
// an obstacle at its mount.
Views place(const frontend::ModelInfo& info, const geometry::StateValues& state, const Component& c) {
  geometry::ModelEvaluator ev(info, state);
  frontend::Diagnostic err;
  std::optional<geometry::Value> v;
  if (c.process) {
    v = ev.evaluate(*c.process->type->own->shape, c.name, &err);
  } else {
    std::optional<Eigen::Isometry3d> root = Eigen::Isometry3d::Identity();
    if (c.decl->place.component) {
      root = ev.frame(c.decl->place.component->text,
                      c.decl->place.mount ? c.decl->place.mount->text : std::string(frontend::kRootFrame), &err);
    } else if (c.decl->place.mount) {
      root = ev.world_mount(c.decl->place.mount->text, &err);
    }
    if (root) v = ev.evaluate(*c.decl->shape, "", &err, {}, *root);
  }
  if (!v) return project(std::nullopt, frontend::located_message(err));
  if (!std::holds_alternative<PlacedShape>(*v)) return project(std::nullopt, "not a shape");
  return project(std::get<PlacedShape>(*v), "");
}

const char* const kStyle = R"(body{font-family:sans-serif;font-size:13px;margin:16px 24px;color:#222;background:white}
h1{font-size:15px;margin:0 0 4px 0}
#status{margin:0 0 8px 0}
#status.bad{color:#b00}
#controls{display:flex;align-items:center;gap:10px;margin:6px 0 2px 0}
#controls button{width:64px}
#controls label{display:inline-flex;align-items:center;gap:4px}
#track{flex:1;position:relative}
#slider{width:100%;margin:0}
#time{font-family:monospace;font-size:14px;min-width:120px}
#ticks{position:relative;height:8px;margin:0 8px}
#ticks div{position:absolute;top:0;width:3px;margin-left:-1px;height:8px;background:#e00000}
#banner{min-height:18px;color:#e00000;font-weight:bold;margin:4px 0}
table{border-collapse:collapse}
td{padding:2px 8px 2px 0;vertical-align:top}
.sw{display:inline-block;width:14px;height:14px;vertical-align:middle;border:1px solid}
.act{color:#555;font-family:monospace}
#violations li{cursor:pointer;color:#b00;margin:2px 0}
#violations li:hover{text-decoration:underline}
#notes{color:#555;font-size:11px}
)";

// The page's program: D is the data (see page()).
const char* const kScript = R"(
(function () {
  var frames = D.frames, comps = D.comps, n = frames.length;
  // Resolve "same as the previous frame" (0) and static components once.
  var res = [], prev = [];
  for (var i = 0; i < n; ++i) {
    var row = [];
    for (var c = 0; c < comps.length; ++c) {
      var v = comps[c].s ? comps[c].s : (frames[i].p[c] === 0 ? prev[c] : frames[i].p[c]);
      row.push(v || [[], []]);
    }
    prev = row;
    res.push(row);
  }
  var b = D.bounds, lo = [], hi = [];
  for (var k = 0; k < 3; ++k) {
    var a = b[2 * k], z = b[2 * k + 1];
    if (!(a <= z)) { a = 0; z = 0; }
    var pad = Math.max(0.05, 0.08 * (z - a));
    lo.push(a - pad); hi.push(z + pad);
  }
  var views = [
    {ax: 0, ay: 1, name: 'top view (x right, y up), metres'},
    {ax: 0, ay: 2, name: 'side view (x right, z up), metres'}];
  var cv = document.getElementById('view'), g = cv.getContext('2d');
  var scale = 1, W = 0, H = 0, dpr = 1;
  // One scale for both views, as large as the window allows: side by side (as pgcd-mc --svg draws them)
  // or, for a scene much wider than high, one above the other, whichever is larger.
  function layout() {
    var sx = hi[0] - lo[0], sy = hi[1] - lo[1], sz = hi[2] - lo[2];
    // Room for the title above and the controls, legend and violations below.
    var below = 150 + 22 * comps.length + (D.viol.length ? 40 + 20 * Math.min(D.viol.length, 3) : 0);
    var aw = Math.max(500, window.innerWidth - 60), ah = Math.max(240, window.innerHeight - 60 - below);
    var side = Math.min((aw - 120) / (2 * sx), (ah - 54) / Math.max(sy, sz));
    var stacked = Math.min((aw - 60) / sx, (ah - 108) / (sy + sz));
    scale = Math.max(side, stacked);
    views.forEach(function (v) { v.w = (hi[v.ax] - lo[v.ax]) * scale; v.h = (hi[v.ay] - lo[v.ay]) * scale; });
    views[0].x0 = 40; views[0].y0 = 30;
    if (side >= stacked) {
      views[1].x0 = views[0].x0 + views[0].w + 60; views[1].y0 = 30;
      W = views[1].x0 + views[1].w + 20; H = 30 + Math.max(views[0].h, views[1].h) + 24;
    } else {
      views[1].x0 = 40; views[1].y0 = views[0].y0 + views[0].h + 54;
      W = 40 + views[0].w + 20; H = views[1].y0 + views[1].h + 24;
    }
    dpr = window.devicePixelRatio || 1;
    cv.width = Math.ceil(W * dpr); cv.height = Math.ceil(H * dpr);
    cv.style.width = W + 'px'; cv.style.height = H + 'px';
  }
  layout();
  var hatch = (function () {
    var p = document.createElement('canvas'); p.width = 6; p.height = 6;
    var q = p.getContext('2d'); q.fillStyle = 'white'; q.fillRect(0, 0, 6, 6);
    q.strokeStyle = '#777'; q.lineWidth = 1.5; q.beginPath();
    q.moveTo(-1, 7); q.lineTo(7, -1); q.moveTo(5, 7); q.lineTo(7, 5); q.moveTo(-1, 1); q.lineTo(1, -1); q.stroke();
    return g.createPattern(p, 'repeat');
  })();
  function fmt(x) { return (Math.abs(x) < 1e-12 ? 0 : x).toFixed(2); }
  // Grid lines 1, 2 or 5 times a power of ten metres apart, at least 12 pixels; labels at least 44.
  function spacing(px) {
    for (var e = -3; e < 6; ++e)
      for (var k = 0; k < 3; ++k) { var s = [1, 2, 5][k] * Math.pow(10, e); if (s * scale >= px) return s; }
    return 1e6;
  }
  function grid(v) {
    var step = spacing(12), label = spacing(44);
    g.font = '9px sans-serif'; g.fillStyle = '#222'; g.lineWidth = 1;
    function labelled(x) { return Math.abs(x / label - Math.round(x / label)) < 1e-6; }
    for (var i = Math.ceil(lo[v.ax] / step); i * step <= hi[v.ax] + 1e-9; ++i) {
      var x = i * step, px = v.x0 + (x - lo[v.ax]) * scale;
      g.strokeStyle = labelled(x) ? '#ddd' : '#f2f2f2'; g.beginPath(); g.moveTo(px, v.y0); g.lineTo(px, v.y0 + v.h); g.stroke();
      if (labelled(x)) g.fillText(fmt(x), px - 8, v.y0 + v.h + 14);
    }
    for (var j = Math.ceil(lo[v.ay] / step); j * step <= hi[v.ay] + 1e-9; ++j) {
      var y = j * step, py = v.y0 + v.h - (y - lo[v.ay]) * scale;
      g.strokeStyle = labelled(y) ? '#ddd' : '#f2f2f2'; g.beginPath(); g.moveTo(v.x0, py); g.lineTo(v.x0 + v.w, py); g.stroke();
      if (labelled(y)) g.fillText(fmt(y), v.x0 - 30, py + 3);
    }
    g.strokeStyle = '#bbb'; g.strokeRect(v.x0, v.y0, v.w, v.h);
    g.font = '13px sans-serif'; g.fillText(v.name, v.x0, v.y0 - 10);
  }
  function path(v, polys) {
    g.beginPath();
    polys.forEach(function (p) {
      for (var k = 0; k < p.length; k += 2) {
        var px = v.x0 + (p[k] - lo[v.ax]) * scale, py = v.y0 + v.h - (p[k + 1] - lo[v.ay]) * scale;
        if (k === 0) g.moveTo(px, py); else g.lineTo(px, py);
      }
      g.closePath();
    });
  }
  // The violations at each frame.
  var at = {};
  D.viol.forEach(function (v, k) { (at[v.f] = at[v.f] || []).push(k); });
  var slider = document.getElementById('slider'), timeEl = document.getElementById('time');
  var banner = document.getElementById('banner'), play = document.getElementById('play');
  var speed = document.getElementById('speed'), trail = document.getElementById('trail');
  trail.onchange = function () { draw(cur); };
  slider.max = Math.max(0, n - 1);
  var ticks = document.getElementById('ticks');
  Object.keys(at).forEach(function (f) {
    var d = document.createElement('div');
    d.style.left = (n > 1 ? 100 * f / (n - 1) : 0) + '%';
    d.title = 'violation at t=' + D.viol[at[f][0]].time;
    ticks.appendChild(d);
  });
  var acts = comps.map(function (c, k) { return document.getElementById('act' + k); });
  var cur = 0;
  function draw(i) {
    cur = Math.max(0, Math.min(n - 1, i));
    slider.value = cur;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = 'white'; g.fillRect(0, 0, W, H);
    if (n === 0) { timeEl.textContent = 'no samples'; return; }
    var t = frames[cur].t;
    timeEl.textContent = 't = ' + t.toFixed(4) + ' / ' + D.end;
    var hot = {}, msgs = [];
    (at[cur] || []).forEach(function (k) {
      D.viol[k].comps.forEach(function (c) { hot[c] = true; });
      msgs.push('violation at t=' + D.viol[k].time + ': ' + D.viol[k].check + ': ' + D.viol[k].msg);
    });
    banner.textContent = msgs.join('  |  ');
    // The trail: faint outlines of the moving components at every tenth of the run before now.
    var ghosts = [];
    if (trail.checked) {
      var T = frames[n - 1].t, f = 0;
      for (var k = 0; k < 10; ++k) {
        var tk = T * k / 10;
        if (tk >= t - 1e-9) break;
        while (f + 1 < n && frames[f + 1].t <= tk + 1e-9) ++f;
        if (f < cur && ghosts.indexOf(f) < 0) ghosts.push(f);
      }
    }
    views.forEach(function (v, vi) {
      grid(v);
      g.save(); g.beginPath(); g.rect(v.x0, v.y0, v.w, v.h); g.clip();
      var drawn = comps.map(function (c, ci) { return [res[cur][ci]]; });
      ghosts.forEach(function (f) {
        comps.forEach(function (c, ci) {
          // An unchanged picture is one object (0 in the data): drawn once, never under the current one.
          if (c.s || drawn[ci].indexOf(res[f][ci]) >= 0) return;
          drawn[ci].push(res[f][ci]);
          g.globalAlpha = 0.3; g.strokeStyle = c.c; g.lineWidth = 1;
          res[f][ci][vi].forEach(function (p) { path(v, [p]); g.stroke(); });
          g.globalAlpha = 1;
        });
      });
      comps.forEach(function (c, ci) {
        var polys = res[cur][ci][vi];
        if (!polys.length) return;
        if (hot[c.n]) {
          path(v, polys);
          g.strokeStyle = 'rgba(255, 200, 0, 0.75)'; g.lineWidth = 9; g.lineJoin = 'round'; g.stroke();
        }
        path(v, polys);
        if (c.o) { g.globalAlpha = 1; g.fillStyle = hatch; } else { g.globalAlpha = 0.18; g.fillStyle = c.c; }
        g.fill('nonzero');
        g.globalAlpha = 1;
        polys.forEach(function (p) {
          path(v, [p]);
          g.strokeStyle = c.c; g.lineWidth = 1.2; g.stroke();
        });
        if (hot[c.n]) {
          path(v, polys);
          g.strokeStyle = '#e00000'; g.lineWidth = 2.5; g.setLineDash([6, 3]); g.stroke(); g.setLineDash([]);
        }
      });
      g.restore();
    });
    // What each process does: its last event up to now.
    comps.forEach(function (c, ci) {
      if (!acts[ci]) return;
      var last = '';
      for (var e = 0; e < D.events.length && D.events[e][0] <= t + 1e-9; ++e)
        if (D.events[e][1] === c.n) last = D.events[e][2];
      acts[ci].textContent = hot[c.n] ? '\u26a0 ' + (last || 'in the violation') : last;
      acts[ci].style.color = hot[c.n] ? '#e00000' : '';
    });
  }
  var playing = false, simT = 0, lastMs = 0;
  function step(ms) {
    if (!playing) return;
    simT += (ms - lastMs) / 1000 * parseFloat(speed.value);
    lastMs = ms;
    var i = cur;
    while (i + 1 < n && frames[i + 1].t <= simT) ++i;
    draw(i);
    if (i >= n - 1) { toggle(false); return; }
    requestAnimationFrame(step);
  }
  function toggle(on) {
    playing = on;
    play.textContent = on ? 'pause' : 'play';
    if (on) {
      if (cur >= n - 1) draw(0);
      simT = n ? frames[cur].t : 0;
      lastMs = performance.now();
      requestAnimationFrame(step);
    }
  }
  play.onclick = function () { toggle(!playing); };
  window.addEventListener('resize', function () { layout(); draw(cur); });
  slider.oninput = function () { toggle(false); draw(parseInt(slider.value, 10)); };
  document.addEventListener('keydown', function (e) {
    if (e.target === speed) return;
    if (e.key === ' ') { e.preventDefault(); toggle(!playing); }
    if (e.key === 'ArrowRight' && e.target !== slider) { toggle(false); draw(cur + 1); }
    if (e.key === 'ArrowLeft' && e.target !== slider) { toggle(false); draw(cur - 1); }
  });
  Array.prototype.forEach.call(document.querySelectorAll('#violations li'), function (li) {
    li.onclick = function () { toggle(false); draw(D.viol[parseInt(li.dataset.k, 10)].f); };
  });
  // The first frame, drawn now (a screenshot needs no timer); #t=T in the address starts at time T.
  var start = 0, m = /t=([-0-9.e]+)/.exec(location.hash);
  if (m) { var want = parseFloat(m[1]); while (start + 1 < n && frames[start + 1].t <= want + 1e-9) ++start; }
  draw(start);
})();
)";

}  // namespace

HtmlRecorder::HtmlRecorder(const frontend::ModelInfo& info) : info_(info) {}

void HtmlRecorder::sample(double t, const geometry::StateValues& state) {
  if (times_.empty()) {
    for (const auto& kv : state) keys_.push_back(kv.first);
  }
  const std::size_t i = times_.size();
  times_.push_back(t);
  bool same = state.size() == keys_.size();
  if (same) {
    std::size_t k = 0;
    for (const auto& kv : state) same = same && kv.first == keys_[k++];
  }
  if (!same) {
    offset_.push_back(static_cast<std::size_t>(-1));
    other_.emplace(i, state);
    return;
  }
  offset_.push_back(values_.size());
  for (const auto& kv : state) values_.push_back(kv.second);
}

geometry::StateValues HtmlRecorder::state_at(std::size_t i) const {
  if (offset_[i] == static_cast<std::size_t>(-1)) return other_.at(i);
  geometry::StateValues s;
  for (std::size_t k = 0; k < keys_.size(); ++k) s.emplace_hint(s.end(), keys_[k], values_[offset_[i] + k]);
  return s;
}

std::vector<std::size_t> HtmlRecorder::kept_samples(const SimulationResult& result) const {
  const std::size_t n = times_.size();
  std::vector<bool> keep(n, n <= kMaxFrames);
  if (n > kMaxFrames) {
    const std::size_t stride = (n + kMaxFrames - 1) / kMaxFrames;
    for (std::size_t i = 0; i < n; i += stride) keep[i] = true;
    keep[n - 1] = true;
    for (const Violation& v : result.violations)
      for (std::size_t i = 0; i < n; ++i)
        if (std::fabs(times_[i] - v.t) <= kSameTime) keep[i] = true;
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  return out;
}

std::vector<HtmlRecorder::Frame> HtmlRecorder::frames(const SimulationResult& result) const {
  std::vector<Frame> out;
  for (const std::size_t i : kept_samples(result)) out.push_back({times_[i], i, nullptr});
  for (const Violation& v : result.violations) {
    const bool sampled = std::any_of(times_.begin(), times_.end(), [&](double t) { return std::fabs(t - v.t) <= kSameTime; });
    const bool added = std::any_of(out.begin(), out.end(), [&](const Frame& f) { return f.violation && std::fabs(f.t - v.t) <= kSameTime; });
    if (sampled || added) continue;
    // After every frame up to its time.
    const auto at = std::find_if(out.begin(), out.end(), [&](const Frame& f) { return f.t > v.t; });
    out.insert(at, Frame{v.t, 0, &v});
  }
  return out;
}

std::string HtmlRecorder::page(const SimulationResult& result, const std::string& title) const {
  const std::vector<Component> comps = components(info_);
  const std::vector<Frame> kept = frames(result);

  // Every component at every kept sample, as JSON text (for the comparisons) and its bounds.
  std::vector<std::vector<std::string>> text(kept.size(), std::vector<std::string>(comps.size()));
  std::vector<std::string> errors(comps.size());
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  auto grow = [&](const std::vector<Polygon>& ps, int ay) {
    for (const Polygon& p : ps)
      for (const P2& q : p) {
        lo[0] = std::min(lo[0], q[0]);
        hi[0] = std::max(hi[0], q[0]);
        lo[ay] = std::min(lo[ay], q[1]);
        hi[ay] = std::max(hi[ay], q[1]);
      }
  };
  for (std::size_t f = 0; f < kept.size(); ++f) {
    const geometry::StateValues state = kept[f].violation ? kept[f].violation->state : state_at(kept[f].sample);
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const Views v = place(info_, state, comps[c]);
      if (!v.error.empty() && errors[c].empty()) errors[c] = "not drawn at t=" + num(kept[f].t) + ": " + v.error;
      grow(v.top, 1);
      grow(v.side, 2);
      text[f][c] = views_json(v);
    }
  }
  std::vector<bool> fixed(comps.size(), !kept.empty());
  for (std::size_t c = 0; c < comps.size(); ++c)
    for (std::size_t f = 1; f < kept.size() && fixed[c]; ++f) fixed[c] = text[f][c] == text[0][c];

  // The frame of each violation: the last kept sample at its time, else the nearest one.
  auto frame_of = [&](double t) -> std::size_t {
    std::size_t best = 0;
    for (std::size_t f = 0; f < kept.size(); ++f) {
      const double d = std::fabs(kept[f].t - t), db = std::fabs(kept[best].t - t);
      if (d <= kSameTime || d < db) best = f;
    }
    return best;
  };

  std::string d = "var D = {";
  d += "\"title\":" + js(title);
  d += ",\"end\":" + js(kept.empty() ? result.end_time : num(kept.back().t));
  d += ",\"bounds\":[";
  for (int k = 0; k < 3; ++k) d += std::string(k ? "," : "") + (lo[k] <= hi[k] ? num(lo[k]) + "," + num(hi[k]) : "0,0");
  d += "]";
  d += ",\"comps\":[";
  for (std::size_t c = 0; c < comps.size(); ++c) {
    d += std::string(c ? "," : "") + "{\"n\":" + js(comps[c].name) + ",\"c\":" + js(comps[c].colour) +
         ",\"o\":" + (comps[c].obstacle ? "true" : "false") + ",\"s\":" + (fixed[c] ? text[0][c] : "null") + "}";
  }
  d += "]";
  d += ",\"viol\":[";
  for (std::size_t k = 0; k < result.violations.size(); ++k) {
    const Violation& v = result.violations[k];
    d += std::string(k ? "," : "") + "{\"time\":" + js(v.time) + ",\"t\":" + num(v.t) + ",\"check\":" + js(v.check) +
         ",\"msg\":" + js(v.message) + ",\"f\":" + std::to_string(kept.empty() ? 0 : frame_of(v.t)) + ",\"comps\":[";
    for (std::size_t i = 0; i < v.components.size(); ++i) d += (i ? "," : "") + js(v.components[i]);
    d += "]}";
  }
  d += "]";
  d += ",\"events\":[";
  bool first = true;
  for (const Event& e : result.events) {
    if (e.process.empty()) continue;
    d += std::string(first ? "" : ",") + "[" + num(e.t) + "," + js(e.process) + "," + js(e.what) + "]";
    first = false;
  }
  d += "]";
  d += ",\"frames\":[\n";
  for (std::size_t f = 0; f < kept.size(); ++f) {
    d += std::string(f ? ",\n" : "") + "{\"t\":" + num(kept[f].t) + ",\"p\":[";
    for (std::size_t c = 0; c < comps.size(); ++c) {
      if (c) d += ",";
      d += fixed[c] || (f > 0 && text[f][c] == text[f - 1][c]) ? "0" : text[f][c];
    }
    d += "]}";
  }
  d += "]};\n";

  const bool bad = result.status != RunStatus::Completed && result.status != RunStatus::UntilReached;
  std::string s;
  s += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>pgcd-run: " + html_escape(title) + "</title>\n";
  s += "<style>\n" + std::string(kStyle) + "</style>\n</head>\n";
  s += "<body data-frames=\"" + std::to_string(kept.size()) + "\" data-samples=\"" + std::to_string(times_.size()) + "\">\n";
  s += "<h1>pgcd-run: " + html_escape(title) + "</h1>\n";
  s += "<p id=\"status\"" + std::string(bad || !result.violations.empty() ? " class=\"bad\"" : "") + ">" +
       html_escape(std::string(to_string(result.status)) + ": " + result.message + " (t=" + result.end_time + ", " +
                   std::to_string(result.samples) + " samples, " + std::to_string(result.violations.size()) +
                   " violation(s), " + std::to_string(result.undecided.size()) + " undecided check(s))") +
       "</p>\n";
  s += "<canvas id=\"view\" width=\"800\" height=\"400\"></canvas>\n";
  s += "<div id=\"controls\"><button id=\"play\">play</button><div id=\"track\"><input id=\"slider\" type=\"range\" min=\"0\" max=\"" +
       std::to_string(kept.empty() ? 0 : kept.size() - 1) + "\" step=\"1\" value=\"0\"><div id=\"ticks\"></div></div><span id=\"time\"></span>"
       "<label>speed <select id=\"speed\">";
  const double end = times_.empty() ? 0 : times_.back();
  const double speeds[] = {0.1, 0.25, 0.5, 1, 2, 5, 10, 50};
  double chosen = 1;
  for (const double v : speeds)
    if (v <= std::max(1.0, end / 10)) chosen = v;
  for (const double v : speeds)
    s += "<option value=\"" + num(v) + "\"" + (v == chosen ? " selected" : "") + ">" + num(v) + "&times;</option>";
  s += "</select></label><label><input id=\"trail\" type=\"checkbox\" checked> trail</label></div>\n<div id=\"banner\"></div>\n";
  s += "<table id=\"legend\">\n";
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const Component& k = comps[c];
    s += "<tr><td><span class=\"sw\" style=\"border-color:" + k.colour + ";background:" +
         (k.obstacle ? std::string("repeating-linear-gradient(45deg,#777 0 2px,#fff 2px 5px)") : k.colour + "66") +
         "\"></span> " + html_escape(k.label) + (fixed[c] && !k.obstacle ? " (does not move)" : "") + "</td><td class=\"act\" id=\"act" +
         std::to_string(c) + "\"></td>" + (errors[c].empty() ? "" : "<td>" + html_escape(errors[c]) + "</td>") + "</tr>\n";
  }
  s += "</table>\n";
  if (!result.violations.empty()) {
    s += "<h1 style=\"margin-top:10px\">violations</h1>\n<ul id=\"violations\">\n";
    for (std::size_t k = 0; k < result.violations.size(); ++k) {
      const Violation& v = result.violations[k];
      s += "<li data-k=\"" + std::to_string(k) + "\">t=" + html_escape(v.time) + ": " + html_escape(v.check) + ": " +
           html_escape(v.message) + "</li>\n";
    }
    s += "</ul>\n";
  }
  for (const std::string& u : result.undecided) s += "<p id=\"undecided\">undecided: " + html_escape(u) + "</p>\n";
  const std::size_t own_moments = static_cast<std::size_t>(std::count_if(kept.begin(), kept.end(), [](const Frame& f) { return f.violation; }));
  s += "<p id=\"notes\">" + std::to_string(kept.size() - own_moments) + " frames of " + std::to_string(times_.size()) +
       " samples" + (own_moments ? " and " + std::to_string(own_moments) + " at a violation's moment after the last sample" : std::string()) + ". The trail: the moving footprints at every tenth of the run. Own footprints and obstacles as the monitor places them, projected: polytopes as the outline of "
       "their vertices, curved shapes through " + std::to_string(kCircleSides) +
       " points per circle. Space plays and pauses, the arrow keys step; a click on a violation shows its moment.</p>\n";
  s += "<script>\n" + d + kScript + "</script>\n</body>\n</html>\n";
  return s;
}

}  // namespace pgcd::runtime
