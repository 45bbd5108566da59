#include "gransph/analysis/bands.hpp"

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "gransph/core/error.hpp"
#include "gransph/io/csv.hpp"
#include "gransph/io/files.hpp"
#include "gransph/io/json.hpp"
#include "gransph/io/render.hpp"
#include "gransph/io/toml_reader.hpp"

namespace fs = std::filesystem;

namespace gransph::analysis {
// The bands are found in the plane of the ring, z = 0 (polar angles about the axis). A 3D run
// (a slab of the ring, extruded along z) is read in its middle section: the particles of the
// layer within half a spacing of the middle of its z range.
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// a mod p in [0, p).
double wrap(double a, double p) { return a - p * std::floor(a / p); }
/// a mod p in [-p/2, p/2).
double wrap_centered(double a, double p) { return wrap(a + 0.5 * p, p) - 0.5 * p; }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

std::vector<BandCrossing> find_bands(const std::vector<double>& g, double ds, double s0, double r,
                                     double min_prominence) {
  const int n = static_cast<int>(g.size());
  std::vector<BandCrossing> out;
  if (n < 3) return out;
  auto at = [&](int m) { return g[static_cast<std::size_t>(((m % n) + n) % n)]; };
  const double gmax = *std::max_element(g.begin(), g.end()), gmin = *std::min_element(g.begin(), g.end());
  const double threshold = std::max(0.2 * (gmax - gmin), min_prominence);
  // Peaks and their prominence: walk each way to the first higher value (or once round).
  std::vector<int> peaks;
  for (int m = 0; m < n; ++m) {
    if (!(at(m) > at(m - 1) && at(m) >= at(m + 1))) continue;
    double lo_l = at(m), lo_r = at(m);
    for (int k = 1; k < n && at(m - k) <= at(m); ++k) lo_l = std::min(lo_l, at(m - k));
    for (int k = 1; k < n && at(m + k) <= at(m); ++k) lo_r = std::min(lo_r, at(m + k));
    if (at(m) - std::max(lo_l, lo_r) >= threshold) peaks.push_back(m);
  }
  const int nb = static_cast<int>(peaks.size());
  for (int b = 0; b < nb; ++b) {
    const int m = peaks[static_cast<std::size_t>(b)];
    // Flanks: the minima between this peak and its neighbours (itself round the circle if alone).
    const int prev = nb > 1 ? peaks[static_cast<std::size_t>((b + nb - 1) % nb)] : m;
    const int next = nb > 1 ? peaks[static_cast<std::size_t>((b + 1) % nb)] : m;
    const int span_l = ((m - prev) % n + n) % n == 0 ? n : ((m - prev) % n + n) % n;
    const int span_r = ((next - m) % n + n) % n == 0 ? n : ((next - m) % n + n) % n;
    int left = m, right = m;
    for (int k = 1; k < span_l; ++k)
      if (at(m - k) < at(left)) left = m - k;
    for (int k = 1; k < span_r; ++k)
      if (at(m + k) < at(right)) right = m + k;
    if (left == m) left = m - 1;
    if (right == m) right = m + 1;
    BandCrossing c;
    c.peak = at(m);
    c.background = std::max(at(left), at(right));
    // Width at a level: walk out to the first sample below it and interpolate.
    auto width = [&](double level) {
      double wl = 0, wr = 0;
      for (int k = m; k > left; --k)
        if (at(k - 1) < level) {
          wl = (m - k) + (at(k) - level) / (at(k) - at(k - 1));
          break;
        } else
          wl = m - (k - 1);
      for (int k = m; k < right; ++k)
        if (at(k + 1) < level) {
          wr = (k - m) + (at(k) - level) / (at(k) - at(k + 1));
          break;
        } else
          wr = (k + 1) - m;
      return (wl + wr) * ds;
    };
    c.fwhm = width(c.background + 0.5 * (c.peak - c.background));
    c.width95 = width(0.95 * c.peak);
    c.integral = 0;
    for (int k = left + 1; k < right; ++k) c.integral += std::max(0.0, at(k) - c.background) * ds;
    // Sub-sample centre: the vertex of the parabola through the peak and its neighbours.
    const double a = at(m - 1), b0 = at(m), d = at(m + 1);
    const double den = a - 2 * b0 + d;
    const double shift = den < 0 ? 0.5 * (a - d) / den : 0.0;
    c.theta = (s0 + (m + 0.5 + shift) * ds) / r;
    out.push_back(c);
  }
  return out;
}

std::vector<Circle> analyse_frame(const LayerFrame& f, const BandSettings& s, double r_in, double r_out) {
  const double period = kTwoPi / s.copies;
  const double l = median(f.spacing);
  const double sigma = 0.5 * l;
  std::vector<double> rad(f.x.size()), th(f.x.size());
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    const Vec2 d = f.x[i] - s.axis;
    rad[i] = d.norm();
    th[i] = wrap(std::atan2(d[1], d[0]) - s.sector_start, period);
  }
  std::vector<Circle> out;
  for (int k = 0; k < s.circles; ++k) {
    Circle c;
    c.fraction = (k + 0.5) / s.circles;
    c.radius = r_in + c.fraction * (r_out - r_in);
    const double arc = c.radius * period;
    const int m_samples = std::max(16, static_cast<int>(std::ceil(arc / (0.25 * l))));
    const double ds = arc / m_samples;
    std::vector<std::size_t> near;
    for (std::size_t i = 0; i < rad.size(); ++i)
      if (std::abs(rad[i] - c.radius) < l && std::isfinite(f.gamma1[i])) near.push_back(i);
    std::vector<double> g(static_cast<std::size_t>(m_samples), 0.0);
    for (int m = 0; m < m_samples; ++m) {
      const double sm = (m + 0.5) * ds;
      double wsum = 0, gsum = 0;
      for (const std::size_t i : near) {
        const double dsa = wrap_centered(th[i] * c.radius - sm, arc);
        const double dr = rad[i] - c.radius;
        if (std::abs(dsa) > 3 * sigma) continue;
        const double w = std::exp(-(dsa * dsa + dr * dr) / (2 * sigma * sigma));
        wsum += w;
        gsum += w * f.gamma1[i];
      }
      g[static_cast<std::size_t>(m)] = wsum > 0 ? gsum / wsum : 0.0;
    }
    c.g_min = *std::min_element(g.begin(), g.end());
    c.g_max = *std::max_element(g.begin(), g.end());
    c.g_median = median(g);
    c.bands = find_bands(g, ds, s.sector_start * c.radius, c.radius, s.min_prominence);
    out.push_back(std::move(c));
  }
  // Band angles per circle's radial bin (see the header).
  const auto orient = band_orientation(f.x, f.gamma1, s.axis, l);
  const double half = 0.5 * (r_out - r_in) / s.circles, deg = std::numbers::pi / 180.0;
  for (auto& c : out) {
    double sc = 0, wc = 0, sw = 0, ww = 0;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      if (std::abs(rad[i] - c.radius) > half || !(f.gamma1[i] > c.g_median)) continue;
      const auto [alpha, w] = orient[i];
      const double a = std::abs(alpha);
      if (a < 10 * deg || a > 80 * deg) continue;
      if (alpha > 0) {
        sc += w * alpha;
        wc += w;
      } else {
        sw += w * alpha;
        ww += w;
      }
    }
    c.weight_ccw = wc;
    c.weight_cw = ww;
    c.psi_ccw = wc > 0 ? sc / wc : 0.0;
    c.psi_cw = ww > 0 ? sw / ww : 0.0;
  }
  return out;
}

std::vector<std::pair<double, double>> band_orientation(const std::vector<Vec2>& x, const std::vector<double>& g,
                                                        const Vec2& axis, double l) {
  // Neighbours through a uniform grid of cell 2 l.
  const double cell = 2.0 * l;
  Vec2 lo = x.front();
  for (const auto& p : x) lo = lo.cwiseMin(p);
  auto key = [&](const Vec2& p) {
    return std::pair<long, long>{static_cast<long>(std::floor((p[0] - lo[0]) / cell)),
                                 static_cast<long>(std::floor((p[1] - lo[1]) / cell))};
  };
  std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < x.size(); ++i) grid[key(x[i])].push_back(i);
  std::vector<std::pair<double, double>> out(x.size(), {0.0, 0.0});
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(g[i])) continue;
    const auto [cx, cy] = key(x[i]);
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (long ix = cx - 1; ix <= cx + 1; ++ix)
      for (long iy = cy - 1; iy <= cy + 1; ++iy) {
        const auto it = grid.find({ix, iy});
        if (it == grid.end()) continue;
        for (const std::size_t j : it->second) {
          const Vec2 d = x[j] - x[i];
          const double r2 = d.squaredNorm();
          if (j == i || r2 > cell * cell || !std::isfinite(g[j])) continue;
          const double w = std::exp(-r2 / (l * l));
          A += w * d * d.transpose();
          b += w * d * (g[j] - g[i]);
        }
      }
    if (std::abs(A.determinant()) < 1e-12 * A.squaredNorm()) continue;
    const Eigen::Vector2d grad = A.ldlt().solve(b);
    const Vec2 er = (x[i] - axis).normalized(), et(-er[1], er[0]);
    const Vec2 t(-grad[1], grad[0]);  // along the band
    double alpha = std::atan2(t.dot(et), t.dot(er));
    if (alpha > 0.5 * std::numbers::pi) alpha -= std::numbers::pi;
    if (alpha <= -0.5 * std::numbers::pi) alpha += std::numbers::pi;
    out[i] = {alpha, grad.squaredNorm()};
  }
  return out;
}

namespace {

struct SetupBody {
  std::string name, model, material;
  double dx = 0;
  Index first = 0, count = 0;
};

struct Setup {
  std::string case_file;
  int copies = 1;
  Vec2 axis = Vec2::Zero();
  std::vector<SetupBody> bodies;
};

Setup read_setup(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / "setup.toml").string();
  if (!fs::exists(path)) throw InputError("bands: no " + path + " (written by gransph run)");
  const toml::value root = io::parse_file(path);
  io::TableReader t(root, "");
  Setup s;
  s.copies = static_cast<int>(t.integer("sector_copies", 1, 3600));
  const auto ax = t.numbers("axis");
  if (ax.size() < 2) t.fail("axis", "expected the axis's x and y");
  s.axis = Vec2(ax[0], ax[1]);
  io::require_dimension(t, path);
  t.string("case");
  s.case_file = t.string("case_file");
  for (auto& b : t.array_of_tables("bodies")) {
    SetupBody sb;
    sb.name = b.string("name");
    sb.model = b.string("model");
    constexpr long kMax = std::numeric_limits<long>::max();
    sb.first = b.integer("first_particle", 0, kMax);
    sb.count = b.integer("particles", 1, kMax);
    b.integer("id", 0, std::numeric_limits<int>::max());
    sb.material = b.string("material");
    sb.dx = b.number("dx");
    b.finish();
    s.bodies.push_back(sb);
  }
  t.finish();
  return s;
}

LayerFrame read_layer(const std::string& vtp, double time, Index first, Index count, const Vec2& axis) {
  if (!fs::exists(vtp)) throw InputError("bands: no frame " + vtp);
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(vtp.c_str());
  r->Update();
  vtkPolyData* poly = r->GetOutput();
  auto* pd = poly->GetPointData();
  vtkDataArray* g = pd->GetArray("gamma1");
  vtkDataArray* m = pd->GetArray("mass");
  vtkDataArray* rho = pd->GetArray("density");
  if (!g || !m || !rho) throw InputError("bands: " + vtp + " lacks gamma1, mass or density");
  if (poly->GetNumberOfPoints() < first + count)
    throw InputError("bands: " + vtp + " holds fewer particles than setup.toml lists");
  LayerFrame f;
  f.time = time;
  f.bore_radius = std::numeric_limits<double>::infinity();
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    f.bore_radius = std::min(f.bore_radius, (Vec2(p[0], p[1]) - axis).norm());
  }
  // 3D: the section z_s nearest the middle of the layer's z range.
  double z_s = 0.0;
  if constexpr (dim == 3) {
    std::vector<double> z;
    for (Index i = first; i < first + count; ++i) z.push_back(poly->GetPoint(i)[2]);
    z_s = io::middle_section(z);
  }
  for (Index i = first; i < first + count; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    const double volume = m->GetComponent(i, 0) / rho->GetComponent(i, 0);
    const double spacing = cell_side(volume);
    if (dim == 3 && !(std::abs(p[2] - z_s) < 0.5 * spacing)) continue;
    f.x.emplace_back(p[0], p[1]);
    f.gamma1.push_back(g->GetComponent(i, 0));
    f.spacing.push_back(spacing);
  }
  return f;
}

}  // namespace

std::vector<std::pair<double, std::string>> frames_until(std::vector<std::pair<double, std::string>> series,
                                                         double until) {
  if (series.empty() || !std::isfinite(until)) return series;
  std::size_t keep = 0;
  for (std::size_t k = 1; k < series.size(); ++k)
    if (std::abs(series[k].first - until) < std::abs(series[keep].first - until)) keep = k;
  series.resize(keep + 1);
  return series;
}

CircleStatistics circle_statistics(const std::vector<Circle>& circles, int copies) {
  CircleStatistics out;
  std::vector<double> counts, spacings, gaps, fwhm, w95;
  double arc = 0, bands = 0;
  for (const auto& c : circles) {
    if (c.bands.empty()) continue;
    const double nfull = static_cast<double>(c.bands.size()) * copies;
    counts.push_back(nfull);
    spacings.push_back(kTwoPi * c.radius / nfull);
    arc += kTwoPi * c.radius;
    bands += nfull;
    std::vector<double> th;
    for (const auto& b : c.bands) {
      fwhm.push_back(b.fwhm);
      w95.push_back(b.width95);
      th.push_back(b.theta);
      out.peak_gamma1 = std::max(out.peak_gamma1, b.peak);
    }
    std::sort(th.begin(), th.end());
    const double period = kTwoPi / copies;
    for (std::size_t k = 0; k < th.size(); ++k)
      gaps.push_back(c.radius * (th.size() == 1 ? period : wrap(th[(k + 1) % th.size()] - th[k], period)));
  }
  out.count_full_circle = mean(counts);
  out.spacing_m = mean(spacings);
  out.spacing_pooled_m = bands > 0 ? arc / bands : 0.0;
  if (gaps.size() > 1) {
    const double mg = mean(gaps);
    double v = 0;
    for (double g : gaps) v += (g - mg) * (g - mg);
    out.spacing_std_m = std::sqrt(v / static_cast<double>(gaps.size() - 1));
  }
  out.fwhm_m = mean(fwhm);
  out.width95_m = mean(w95);
  return out;
}

BandReport analyse_run(const std::string& run_dir, const std::string& body, const BandSettings& settings) {
  const Setup setup = read_setup(run_dir);
  const SetupBody* layer = nullptr;
  for (const auto& b : setup.bodies) {
    if (!body.empty() ? b.name == body : b.model == "anand_gu") {
      if (layer && body.empty())
        throw InputError("bands: several anand_gu bodies in " + run_dir + "; name one with --body");
      layer = &b;
    }
  }
  if (!layer)
    throw InputError("bands: no body " +
                     (body.empty() ? std::string("with the anand_gu law") : "named '" + body + "'") + " in " + run_dir +
                     "/setup.toml");
  BandSettings s = settings;
  s.copies = setup.copies;
  s.axis = setup.axis;
  const auto series = frames_until(io::read_series(run_dir), s.until);
  if (series.size() < 2)
    throw InputError("bands: the series in " + run_dir + " needs at least two frames" +
                     (std::isfinite(s.until) ? " up to --until" : ""));

  BandReport rep;
  rep.body = layer->name;
  rep.material = layer->material;
  rep.spacing = layer->dx;
  rep.case_file = setup.case_file;
  rep.copies = s.copies;
  std::vector<std::size_t> inner_row, outer_row;
  for (std::size_t fi = 0; fi < series.size(); ++fi) {
    const LayerFrame f = read_layer(series[fi].second, series[fi].first, layer->first, layer->count, s.axis);
    rep.bore.push_back(f.bore_radius);
    std::vector<double> rad(f.x.size());
    for (std::size_t i = 0; i < f.x.size(); ++i) rad[i] = (f.x[i] - s.axis).norm();
    if (fi == 0) {  // the initial rows: particle order is kept from frame to frame
      const double l = median(f.spacing);
      const double lo = *std::min_element(rad.begin(), rad.end()), hi = *std::max_element(rad.begin(), rad.end());
      for (std::size_t i = 0; i < rad.size(); ++i) {
        if (rad[i] < lo + 0.5 * l) inner_row.push_back(i);
        if (rad[i] > hi - 0.5 * l) outer_row.push_back(i);
      }
    }
    auto row_radius = [&](const std::vector<std::size_t>& row) {
      double sum = 0;
      for (const auto i : row) sum += rad[i];
      return sum / static_cast<double>(row.size());
    };
    rep.times.push_back(f.time);
    rep.r_in.push_back(row_radius(inner_row));
    rep.r_out.push_back(row_radius(outer_row));
    rep.frames.push_back(analyse_frame(f, s, rep.r_in.back(), rep.r_out.back()));
  }

  // Final-frame statistics.
  const auto& last = rep.frames.back();
  rep.last = circle_statistics(last, s.copies);

  // Initiation: the first frame with a band; its site is the circle of the highest peak.
  for (std::size_t fi = 0; fi < rep.frames.size() && !rep.initiation_time_s; ++fi) {
    double best = -1;
    for (const auto& c : rep.frames[fi])
      for (const auto& b : c.bands)
        if (b.peak - b.background > best) {
          best = b.peak - b.background;
          rep.initiation_fraction = c.fraction;
        }
    if (best >= 0) rep.initiation_time_s = rep.times[fi];
  }
  // Tip speed: the outermost circle with a band, measured from the inner boundary, against time,
  // fitted from initiation until it first reaches 90% of its largest value.
  if (rep.initiation_time_s) {
    std::vector<double> t, d;
    for (std::size_t fi = 0; fi < rep.frames.size(); ++fi) {
      double dist = -1;
      for (const auto& c : rep.frames[fi])
        if (!c.bands.empty()) dist = std::max(dist, c.radius - rep.r_in[fi]);
      if (dist >= 0) {
        t.push_back(rep.times[fi]);
        d.push_back(dist);
      }
    }
    const double dmax = d.empty() ? 0 : *std::max_element(d.begin(), d.end());
    std::size_t end = 0;
    while (end < d.size() && d[end] < 0.9 * dmax) ++end;
    if (end >= 1) {
      const auto n = static_cast<double>(end + 1);
      double st = 0, sd = 0, stt = 0, std_ = 0;
      for (std::size_t k = 0; k <= end; ++k) {
        st += t[k];
        sd += d[k];
        stt += t[k] * t[k];
        std_ += t[k] * d[k];
      }
      const double den = n * stt - st * st;
      if (den > 0) rep.band_speed_m_per_s = (n * std_ - st * sd) / den;
    }
  }
  // Strains (cases/README.md "Band analysis"): e_t at the layer's inner boundary; e_s from the bands on the
  // innermost circle.
  rep.global_tangential_strain = rep.r_in.back() / rep.r_in.front() - 1.0;
  if (!last.empty()) {
    const auto& c = last.front();
    double es = 0, disp = 0;
    // The circle's band angle: the weighted mean of the two sets' magnitudes.
    const double wsum = c.weight_ccw + c.weight_cw;
    const double psi = wsum > 0 ? (c.weight_ccw * c.psi_ccw - c.weight_cw * c.psi_cw) / wsum : 0.0;
    for (const auto& b : c.bands) {
      es += 0.5 * std::sin(2.0 * psi) * b.integral;
      disp += std::cos(psi) * b.integral;
    }
    rep.localized_strain = -s.copies * es / (kTwoPi * c.radius);
    rep.total_band_displacement_m = s.copies * disp;
  }
  rep.homogeneous_strain = rep.global_tangential_strain - rep.localized_strain;
  return rep;
}

namespace {

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string num(const std::optional<double>& v) {
  if (!v) return "null";
  std::ostringstream o;
  o << std::setprecision(6) << *v;
  return o.str();
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

void write_band_report(const BandReport& r, const std::string& out_dir, const std::string& reference_csv) {
  fs::create_directories(out_dir);
  const fs::path d(out_dir);
  io::JsonWriter j(6);
  const auto optional = [&](const std::optional<double>& v) {
    if (v)
      j.number(*v);
    else
      j.null();
  };
  j.begin_object();
  j.line(2).key("layer_body").string(r.body);
  j.line(2).key("layer_material").string(r.material);
  j.line(2).key("sector_copies").integer(r.copies);
  j.line(2).key("particle_spacing_m").number(r.spacing);
  j.line(2).key("final_time_s").number(r.times.back());
  j.line(2).key("band_count_full_circle").number(r.last.count_full_circle);
  j.line(2).key("band_spacing_m").number(r.last.spacing_m);
  j.line(2).key("band_spacing_pooled_m").number(r.last.spacing_pooled_m);
  j.line(2).key("band_spacing_std_m").number(r.last.spacing_std_m);
  j.line(2).key("band_thickness_fwhm_m").number(r.last.fwhm_m);
  j.line(2).key("band_thickness_95pct_m").number(r.last.width95_m);
  j.line(2).key("peak_gamma1").number(r.last.peak_gamma1);
  j.line(2).key("initiation_time_s");
  optional(r.initiation_time_s);
  j.line(2).key("initiation_radial_fraction");
  optional(r.initiation_fraction);
  j.line(2).key("band_tip_speed_m_per_s");
  optional(r.band_speed_m_per_s);
  j.line(2).key("layer_inner_radius_initial_m").number(r.r_in.front());
  j.line(2).key("layer_inner_radius_final_m").number(r.r_in.back());
  j.line(2).key("layer_outer_radius_final_m").number(r.r_out.back());
  j.line(2).key("bore_radius_initial_m").number(r.bore.front());
  j.line(2).key("bore_radius_final_m").number(r.bore.back());
  j.line(2).key("bore_radius_min_m").number(*std::min_element(r.bore.begin(), r.bore.end()));
  j.line(2).key("global_tangential_strain").number(r.global_tangential_strain);
  j.line(2).key("localized_tangential_strain").number(r.localized_strain);
  j.line(2).key("homogeneous_tangential_strain").number(r.homogeneous_strain);
  j.line(2).key("total_band_displacement_m").number(r.total_band_displacement_m);
  j.line(0).end_object();
  io::write_atomically((d / "bands.json").string(), j.str() + "\n");

  std::string circles =
      io::csv_header({"time_s", "radius_m", "radial_fraction", "bands_in_cell", "band_count_full_circle",
                      "mean_spacing_m", "mean_fwhm_m", "mean_width95_m", "gamma1_min", "gamma1_median", "gamma1_max"});
  std::string history =
      io::csv_header({"time_s", "radial_fraction", "radius_m", "strongest_band_peak_gamma1", "gamma1_median"});
  for (std::size_t fi = 0; fi < r.frames.size(); ++fi)
    for (const auto& c : r.frames[fi]) {
      std::vector<double> fw, w9;
      double strongest = c.g_median;
      for (const auto& b : c.bands) {
        fw.push_back(b.fwhm);
        w9.push_back(b.width95);
        strongest = std::max(strongest, b.peak);
      }
      const double n = static_cast<double>(c.bands.size()) * r.copies;
      circles += io::CsvRow(8)
                     .cells(r.times[fi], c.radius, c.fraction, c.bands.size(), n, n > 0 ? kTwoPi * c.radius / n : 0.0,
                            mean(fw), mean(w9), c.g_min, c.g_median, c.g_max)
                     .str();
      history += io::CsvRow(8).cells(r.times[fi], c.fraction, c.radius, strongest, c.g_median).str();
    }
  // Fig. 8: band angle to the radial direction against radius, final frame; the two sets (an
  // empty cell where a set has no band).
  std::string angles = io::csv_header({"radius_m", "radial_fraction", "ccw_angle_deg", "cw_angle_deg",
                                       "angle_between_sets_deg", "ccw_weight", "cw_weight"});
  for (const auto& c : r.frames.back()) {
    const double k = 180.0 / std::numbers::pi;
    const bool a = c.weight_ccw > 0, b = c.weight_cw > 0;
    using opt = std::optional<double>;
    angles += io::CsvRow(6)
                  .cells(c.radius, c.fraction, a ? opt(c.psi_ccw * k) : opt(), b ? opt(-c.psi_cw * k) : opt(),
                         a && b ? opt((c.psi_ccw - c.psi_cw) * k) : opt(), c.weight_ccw, c.weight_cw)
                  .str();
  }
  io::write_atomically((d / "bands_circles.csv").string(), circles);
  io::write_atomically((d / "band_history.csv").string(), history);
  io::write_atomically((d / "band_angles.csv").string(), angles);
  std::string collapse = io::csv_header(
      {"time_s", "bore_radius_m", "layer_inner_radius_m", "layer_outer_radius_m", "global_tangential_strain"});
  for (std::size_t fi = 0; fi < r.times.size(); ++fi)
    collapse +=
        io::CsvRow(8).cells(r.times[fi], r.bore[fi], r.r_in[fi], r.r_out[fi], r.r_in[fi] / r.r_in.front() - 1.0).str();
  io::write_atomically((d / "collapse.csv").string(), collapse);

  // Comparison with Tables 6-7: the reference rows of the layer's material beside this run.
  std::ifstream ref(reference_csv);
  if (!ref) throw InputError("bands: cannot read the reference table " + reference_csv);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(ref, line)) {
    if (line.empty() || line[0] == '#') continue;
    auto cells = split_csv(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells.size() != header.size())
      throw InputError("bands: " + reference_csv + ": a row has " + std::to_string(cells.size()) +
                       " cells, the header " + std::to_string(header.size()));
    const std::string m = lower(cells[0]);
    const std::string want = lower(r.material);
    if (want.find(m) != std::string::npos || m.find(want) != std::string::npos) rows.push_back(cells);
  }
  std::ostringstream ours;
  ours << std::setprecision(4);
  const std::string material = rows.empty() ? r.material : rows.front()[0];
  std::ostringstream label;
  label << "gransph_sph_" << std::lround(r.spacing * 1e6) << "um_"
        << (r.copies > 1 ? std::to_string(std::lround(360.0 / r.copies)) + "deg" : std::string("ring"));
  std::vector<std::string> mine = {material,
                                   label.str(),
                                   num(r.last.fwhm_m * 1e6),
                                   num(r.last.spacing_m * 1e3),
                                   num(r.last.count_full_circle),
                                   num(r.total_band_displacement_m * 1e6),
                                   num(r.global_tangential_strain),
                                   num(r.localized_strain),
                                   num(r.band_speed_m_per_s)};
  for (auto& c : mine)
    if (c == "null") c.clear();
  rows.insert(rows.begin(), mine);
  std::ostringstream csv, md;
  for (std::size_t k = 0; k < header.size(); ++k) csv << (k ? "," : "") << header[k];
  csv << '\n';
  md << "| ";
  for (const auto& h : header) md << h << " | ";
  md << "\n|";
  for (std::size_t k = 0; k < header.size(); ++k) md << "---|";
  md << '\n';
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) csv << (k ? "," : "") << row[k];
    csv << '\n';
    md << "| ";
    for (const auto& c : row) md << (c.empty() ? "-" : c) << " | ";
    md << '\n';
  }
  md << "\nband_thickness_um of gransph_sph is the FWHM: the width of gamma1 at half the band's height above its "
        "background (the higher of the two flanking minima). The paper's 95% width, between the points where gamma1 "
        "falls to 0.95 of its peak, is "
     << num(r.last.width95_m * 1e6)
     << " um: it measures only the band's top, so it is the smaller of the two on a sharp band over a low background, "
        "and the larger only on a low band over a high background (background above 0.9 of the peak). Spacing and "
        "count are scaled to the full circumference; strains are at the layer's inner boundary.\n";
  io::write_atomically((d / "bands_comparison.csv").string(), csv.str());
  io::write_atomically((d / "bands_comparison.md").string(), md.str());
}

}  // namespace gransph::analysis
