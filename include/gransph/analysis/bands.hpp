#pragma once
// Shear-band statistics of a cylinder-collapse run (cases/README.md "Band analysis"), from the field
// gamma1 (the distortion mechanism's accumulated plastic shear strain) of the granular layer.
//
// In every frame, gamma1 is sampled on circles about the axis through the layer (radial
// fractions (k + 1/2)/n of its current thickness): a Gaussian average over the particles within
// one spacing l of the circle, width l/2 in arc length, every l/4. On each circle (periodic over
// the sector's arc or the full circle) a band is a peak of prominence above
// max(0.2 (max - min), min_prominence). Per band: its centre, peak, background (the higher of
// the flanking minima), the FWHM (width at background + (peak - background)/2), the paper's 95%
// width (between the points where gamma1 = 0.95 peak) and the integral D = int (gamma1 - bg)+ ds
// along the arc between its flanking minima.
// Band angles (Fig. 8) come from the orientation of the field, not from matching peaks between
// circles (ambiguous where the two sets cross): at every layer particle the gradient of gamma1
// by weighted least squares over its neighbours within 2 l; the band runs across the gradient,
// at alpha in (-90, 90] deg to the radial direction. Per circle's radial bin, with weights
// |grad gamma1|^2 over the particles above the circle's median gamma1, psi_ccw is the mean
// alpha over alpha in [10, 80] deg and psi_cw over [-80, -10] deg (radial and tangential
// directions are left out: the background's own radial gradient points there).
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::analysis {

/// One band's crossing of one circle.
struct BandCrossing {
  double theta;       ///< polar angle of the centre, rad
  double peak;        ///< gamma1 at the centre
  double background;  ///< higher flanking minimum
  double fwhm;        ///< full width at half maximum above background, m (arc length)
  double width95;     ///< width between the points at 0.95 peak, m
  double integral;    ///< int (gamma1 - background)+ ds across the band, m
};

struct Circle {
  double radius;    ///< m (current)
  double fraction;  ///< radial position in the layer, 0 = inner boundary
  double g_min, g_max, g_median;
  std::vector<BandCrossing> bands;
  double psi_ccw = 0, psi_cw = 0;  ///< mean band angles to the radial direction, rad (0: no data)
  double weight_ccw = 0, weight_cw = 0;
};

/// The particles of the granular layer in one frame.
struct LayerFrame {
  double time;
  std::vector<Vec2> x;
  std::vector<double> gamma1;
  std::vector<double> spacing;  ///< sqrt(m / rho), m
  double bore_radius = 0;       ///< smallest distance of any particle (all bodies) from the axis, m
};

struct BandSettings {
  Vec2 axis = Vec2::Zero();
  int copies = 1;             ///< rotational copies (1: the full ring is simulated)
  double sector_start = 0.0;  ///< rad
  int circles = 8;
  double min_prominence = 0.02;  ///< absolute floor of a band's prominence (gamma1)
  /// The report as of this time, s: the frames up to the one nearest it (infinity: every frame).
  double until = std::numeric_limits<double>::infinity();
};

/// The frames of a series (time, file; sorted by time) up to and including the one nearest
/// `until` (ties: the earlier); all of them for an infinite `until`.
std::vector<std::pair<double, std::string>> frames_until(std::vector<std::pair<double, std::string>> series,
                                                         double until);

/// Sample and detect the bands of one frame.
std::vector<Circle> analyse_frame(const LayerFrame& f, const BandSettings& s, double r_in, double r_out);

/// Bands on a periodic profile g sampled every ds (arc length) starting at s0 on a circle of
/// radius r (the pure core of analyse_frame, tested on synthetic profiles).
std::vector<BandCrossing> find_bands(const std::vector<double>& g, double ds, double s0, double r,
                                     double min_prominence);

/// The band orientation alpha (rad, (-pi/2, pi/2], to the radial direction about `axis`) and
/// weight |grad g|^2 at every particle, from the least-squares gradient of g over neighbours
/// within 2 l.
std::vector<std::pair<double, double>> band_orientation(const std::vector<Vec2>& x, const std::vector<double>& g,
                                                        const Vec2& axis, double l);

/// One frame's band statistics over its circles with bands, scaled to the full circle.
struct CircleStatistics {
  double count_full_circle = 0;  ///< mean over circles of bands x copies
  /// Mean over circles of 2 pi r / (bands x copies). A circle with one or two bands (the outer
  /// circles, where few bands reach) weighs as much as one with sixty, and dominates the mean.
  double spacing_m = 0;
  /// Pooled: sum over circles of 2 pi r over the sum of bands x copies: the arc per band of all
  /// circles together, each circle weighted by its count. It follows the count where the mean
  /// follows the few-band circles (cases/README.md "Band analysis").
  double spacing_pooled_m = 0;
  double spacing_std_m = 0;          ///< standard deviation of the gaps between adjacent band centres
  double fwhm_m = 0, width95_m = 0;  ///< means over all bands
  double peak_gamma1 = 0;
};
CircleStatistics circle_statistics(const std::vector<Circle>& circles, int copies);

/// The whole-run statistics written to bands.json.
struct BandReport {
  std::string body;       ///< the layer body's name
  std::string material;   ///< its material's name (matched against the reference table)
  std::string case_file;  ///< the case the run came from (setup.toml)
  int copies = 1;
  double spacing = 0;  ///< the layer's particle spacing, m
  std::vector<double> times;
  std::vector<std::vector<Circle>> frames;  ///< per frame, per circle
  std::vector<double> r_in, r_out;          ///< per frame: mean radius of the initial inner/outer rows, m
  std::vector<double> bore;                 ///< per frame: the bore's radius (closest particle to the axis), m
  CircleStatistics last;                    ///< the final frame's, over all circles
  std::optional<double> initiation_time_s, initiation_fraction;  ///< first frame with a band
  std::optional<double> band_speed_m_per_s;                      ///< slope of the outermost band radius - r_in
  double global_tangential_strain = 0;                           ///< r_in(t)/r_in(0) - 1, final
  double localized_strain = 0;                                   ///< e_s (README formula), final, inner circle
  double homogeneous_strain = 0;                                 ///< e_h = e_t - e_s
  double total_band_displacement_m = 0;                          ///< copies x sum cos(psi) D on the inner circle
};

/// Read a run directory (setup.toml, the .pvd series and its frames) and analyse every frame.
/// `body`: the granular body's name (default: the only anand_gu body).
BandReport analyse_run(const std::string& run_dir, const std::string& body, const BandSettings& s);

/// Write bands.json, bands_circles.csv, band_angles.csv, band_history.csv, collapse.csv and the comparison
/// with the paper's Tables 6-7 (bands_comparison.csv and .md) into `out_dir`.
void write_band_report(const BandReport& r, const std::string& out_dir, const std::string& reference_csv);

}  // namespace gransph::analysis
