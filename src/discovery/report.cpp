#include "gransph/discovery/report.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "gransph/io/csv.hpp"
#include "gransph/io/files.hpp"
#include "gransph/io/json.hpp"
#include "gransph/materials/material.hpp"

namespace gransph::discovery {

namespace {

/// Ten significant digits for every number of report.json.
constexpr int kJsonDigits = 10;

/// The unit of a law parameter, from the law's parameter table ("1": a pure number).
std::string unit_of(const std::string& law, const std::string& name) {
  const auto info = materials::find_parameter(law, name);
  return info ? std::string(info->unit) : std::string("?");
}
/// " unit" after a value, nothing for a pure number.
std::string after(const std::string& law, const std::string& name) {
  const std::string u = unit_of(law, name);
  return u == "1" ? "" : " " + u;
}

/// What each outcome means, one line (cases/README.md "Discrepancy workflow", Outcomes).
std::string outcome_text(const std::string& o) {
  if (o == kConsistent) return "consistent";
  if (o == kLookAlike) return "consistent, with a look-alike warning";
  if (o == kAmbiguous) return "ambiguous";
  return "unexplained";
}

/// `profiles`: one per parameter (the final fit's), or none.
void fit_json(io::JsonWriter& j, const std::string& law, const Fitted& f,
              const std::vector<ProfileInterval>& profiles = {}) {
  j.begin_object().key("chi2").number(f.chi2).key("parameters").begin_array();
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    j.begin_object().key("name").string(f.parameters[k].name).key("unit").string(unit_of(law, f.parameters[k].name));
    j.key("value").number(f.values[k]);
    j.key("sigma").number(f.sigma[k]).key("at_bound").boolean(f.at_bound[k]);
    if (k < profiles.size()) {
      const auto& i = profiles[k];
      j.key("profile_1sigma").begin_object().key("lower").number(i.lower).key("upper").number(i.upper);
      j.key("lower_at_range_end").boolean(i.lower_open).key("upper_at_range_end").boolean(i.upper_open).end_object();
    }
    j.end_object();
  }
  j.end_array().end_object();
}

void detection_json(io::JsonWriter& j, const Detection& d) {
  j.begin_object().key("chi2").number(d.chi2).key("dof").number(d.dof).key("chi2_per_dof").number(d.chi2_per_dof());
  j.key("p_value").number(d.p_value).key("runs_z").number(d.runs.statistic).key("runs_p").number(d.runs.p_value);
  j.key("ljung_box_q").number(d.ljung_box.statistic).key("ljung_box_p").number(d.ljung_box.p_value);
  j.key("ljung_box_lags").integer(d.ljung_box_lags);
  j.key("consistent").boolean(d.consistent).key("whiteness_only").boolean(d.whiteness_only);
  j.key("windows").begin_array();
  for (const auto& w : d.windows) {
    j.begin_object().key("window").string(w.window).key("phase").string(w.phase).key("channel").string(w.channel);
    j.key("points").integer(static_cast<long long>(w.points)).key("chi2").number(w.chi2).key("dof").number(w.dof);
    j.key("p_holm").number(w.p_holm).key("mean_residual_sigma").number(w.mean_residual);
    j.key("max_residual_sigma").number(w.max_residual).key("flagged").boolean(w.flagged).end_object();
  }
  j.end_array().end_object();
}

void strings_json(io::JsonWriter& j, const std::vector<std::string>& v) {
  j.begin_array();
  for (const auto& s : v) j.string(s);
  j.end_array();
}

std::string report_json(const Problem& p, const Report& r, const std::vector<ProfileInterval>& prof) {
  io::JsonWriter j(kJsonDigits);
  j.begin_object();
  j.line(2).key("experiment").string(p.experiment().path);
  j.line(2).key("outcome").string(r.outcome);
  j.line(2).key("stop").string(r.stop);
  j.line(2).key("added");
  strings_json(j, r.added);
  j.line(2).key("partial");
  strings_json(j, r.partial);
  j.line(2).key("look_alike").string(r.look_alike);
  j.line(2).key("whiteness").string(r.whiteness);
  j.line(2).key("one_sided");
  strings_json(j, r.one_sided);
  j.line(2).key("calibration").begin_array();
  for (const auto& c : r.calibration) {
    j.line(4).begin_object().key("effect").string(c.effect).key("parameter").string(c.parameter);
    j.key("unit").string(c.unit).key("value").number(c.value).key("sigma").number(c.sigma).key("calibrated");
    if (c.calibrated)
      j.number(*c.calibrated);
    else
      j.null();
    j.key("plausible_lower").number(c.plausible_lower).key("plausible_upper").number(c.plausible_upper);
    j.key("distance_sigma").number(c.sigmas).key("ratio").number(c.ratio);
    j.key("outside_plausible").boolean(c.outside_plausible).key("far_from_calibration").boolean(c.far_from_calibration);
    j.end_object();
  }
  j.line(2).end_array();
  j.line(2).key("ambiguous");
  strings_json(j, r.ambiguous);
  j.line(2).key("separating_loading").string(r.separating_loading);
  j.line(2).key("separation_in_sigma").number(r.separation);
  j.line(2).key("separation_between").string(r.separation_between);
  j.line(2).key("model_evaluations").integer(r.evaluations);
  j.line(2).key("wall_time_s").number(r.wall_time);
  j.line(2).key("initial_fit");
  fit_json(j, p.law(), r.initial);
  j.line(2).key("final_fit");
  fit_json(j, p.law(), r.final, prof);
  j.line(2).key("final_detection");
  detection_json(j, r.final_detection);
  j.line(2).key("iterations").begin_array();
  for (const auto& it : r.iterations) {
    // One iteration: its detection, scores and tries each from a line of their own.
    j.line(4).begin_object().key("detection");
    detection_json(j, it.detection);
    j.line(5).key("scores").begin_array();
    for (std::size_t k = 0; k < it.scores.size(); ++k) {
      const auto& s = it.scores[k];
      j.begin_object().key("effect").string(s.effect).key("lm").number(s.lm).key("p_value").number(s.p_value);
      j.key("probe").number(s.probe);
      j.key("refit_start").number(s.refit_start.at(effect(s.effect).parameters.front().fit.name));
      j.key("explained_share").number(s.explained).key("collinearity").begin_array();
      for (std::size_t q = 0; q < it.scores.size(); ++q) j.number(it.collinearity[k][q]);
      j.end_array().end_object();
    }
    j.end_array();
    j.line(5).key("tried").begin_array();
    for (const auto& d : it.tried) {
      j.begin_object().key("effect").string(d.effect).key("lrt").number(d.lrt).key("lrt_p").number(d.lrt_p);
      j.key("delta_bic").number(d.delta_bic).key("explained_share").number(d.explained);
      j.key("accepted").boolean(d.accepted).key("main_at_bound").boolean(d.main_at_bound);
      j.key("bound_flat").boolean(d.bound_flat).key("bound_rise").number(d.bound_rise);
      j.key("beyond_range").boolean(d.beyond_range).key("fit");
      fit_json(j, p.law(), d.fit);
      j.key("flags");
      strings_json(j, d.flags);
      j.end_object();
    }
    j.end_array();
    j.line(5).key("added").string(it.added).key("outcome").string(it.outcome).end_object();
  }
  j.line(2).end_array();
  j.line(0).end_object();
  return j.str() + "\n";
}

}  // namespace

void write_report(const Problem& p, const Report& r, const std::string& dir, bool profiles) {
  std::vector<ProfileInterval> prof;
  if (profiles)
    for (std::size_t k = 0; k < r.final.parameters.size(); ++k) prof.push_back(profile(p, r.final, k, 1.0));
  std::filesystem::create_directories(dir);
  io::write_atomically(dir + "/report.json", report_json(p, r, prof));

  // Markdown: what a reader needs first.
  const std::string& law = p.law();
  std::ostringstream m;
  m << std::setprecision(4);
  m << "# Discrepancy report: " << p.experiment().path << "\n\n";
  m << "Outcome: **" << outcome_text(r.outcome) << "**";
  if (!r.added.empty()) {
    m << "; effects added:";
    for (const auto& a : r.added) m << " `" << a << "`";
  }
  m << ". " << r.evaluations << " model evaluations, " << r.wall_time << " s.\n\n";
  if (!r.stop.empty()) m << "Why: " << r.stop << ".\n\n";
  if (!r.partial.empty()) {
    m << "Not established: ";
    for (std::size_t k = 0; k < r.partial.size(); ++k) m << (k ? ", " : "") << "`" << r.partial[k] << "`";
    m << " removed part of the misfit on the way, but what is left is not noise; the outcome does not stand on "
         "them (the final fit below includes them).\n\n";
  }
  if (!r.look_alike.empty()) {
    m << "Look-alike warning (a fitted value outside its plausible range, or beyond a factor " << kLookAlikeFactor
      << " of its calibration, by more than 3 sigma):\n\n";
    std::istringstream lines(r.look_alike);
    for (std::string line; std::getline(lines, line);) m << "- " << line << "\n";
    m << "\n";
  }
  if (!r.whiteness.empty()) m << "Whiteness: " << r.whiteness << ".\n\n";
  for (const auto& o : r.one_sided) m << "Bounded on one side: " << o << ".\n\n";
  if (!r.ambiguous.empty()) m << "Ambiguous pair: `" << r.ambiguous[0] << "` and `" << r.ambiguous[1] << "`. ";
  if (!r.ambiguous.empty() || !r.look_alike.empty() || !r.partial.empty()) {
    if (r.separating_loading.empty())
      m << "No other loading is available to separate them (the experiment's [[loadings]], or the point tier's "
           "defaults).\n\n";
    else
      m << "The loading that would tell them apart: " << r.separating_loading << ". There " << r.separation_between
        << " differ by up to " << r.separation << " sigma.\n\n";
  }
  m << "| | chi2/dof | p | runs p | Ljung-Box p | flagged windows |\n|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& label, const Detection& d) {
    std::string fl;
    for (const auto& w : d.windows)
      if (w.flagged) fl += (fl.empty() ? "" : ", ") + w.window;
    m << "| " << label << " | " << d.chi2_per_dof() << " | " << d.p_value << " | " << d.runs.p_value << " | "
      << d.ljung_box.p_value << " | " << (fl.empty() ? "none" : fl) << " |\n";
  };
  for (std::size_t i = 0; i < r.iterations.size(); ++i)
    row("iteration " + std::to_string(i + 1) + " (before)", r.iterations[i].detection);
  row("final", r.final_detection);
  if (!r.final.parameters.empty()) {
    m << "\nFinal fit (sigma from the Jacobian; the profile-likelihood interval, delta chi2 = 1, is "
      << (profiles ? "the honest one where the model is not linear over a sigma" : "not computed: `--profile`")
      << "):\n\n";
    m << "| parameter | unit | value | sigma | profile interval (delta chi2 = 1) |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < r.final.parameters.size(); ++k) {
      m << "| " << r.final.parameters[k].name << " | " << unit_of(law, r.final.parameters[k].name) << " | "
        << r.final.values[k] << (r.final.at_bound[k] ? " (at its bound)" : "") << " | " << r.final.sigma[k] << " | ";
      if (k < prof.size())  // six digits: the interval is often narrower than the value's fourth
        m << std::setprecision(6) << (prof[k].lower_open ? "(range end) " : "") << prof[k].lower << " .. "
          << prof[k].upper << (prof[k].upper_open ? " (range end)" : "") << std::setprecision(4);
      else
        m << "-";
      m << " |\n";
    }
  }
  if (!r.calibration.empty()) {
    m << "\nThe added terms against their priors (the law's parameter table, `gransph laws`):\n\n";
    m << "| parameter | unit | value | calibrated | distance (sigma) | ratio | plausible range | look-alike |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : r.calibration) {
      m << "| " << c.parameter << " | " << c.unit << " | " << c.value << " | ";
      if (c.calibrated)
        m << *c.calibrated << " | " << c.sigmas << " | " << c.ratio << " | ";
      else
        m << "none stated | - | - | ";
      m << c.plausible_lower << " .. " << c.plausible_upper << " | "
        << (c.outside_plausible      ? "outside the range"
            : c.far_from_calibration ? "far from calibration"
                                     : "no")
        << " |\n";
    }
  }
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    const auto& it = r.iterations[i];
    m << "\n## Iteration " << i + 1 << "\n\n";
    // Every iteration says what its detection found, so no heading stands alone.
    std::size_t flagged = 0;
    for (const auto& w : it.detection.windows) flagged += w.flagged;
    m << "Before it: chi2/dof " << it.detection.chi2_per_dof() << " on " << it.detection.dof << " dof, "
      << (it.detection.consistent ? "consistent with noise" : "not consistent with noise") << ", " << flagged
      << " window" << (flagged == 1 ? "" : "s") << " flagged.\n\n";
    for (const auto& w : it.detection.windows)
      if (w.flagged)
        m << "- disagreement in window `" << w.window << "` (phase " << w.phase << ", channel "
          << (w.channel.empty() ? "all" : w.channel) << "): chi2 " << w.chi2 << " on " << w.dof << " dof, Holm p "
          << w.p_holm << ", mean residual " << w.mean_residual << " sigma, largest " << w.max_residual << " sigma\n";
    if (!it.scores.empty()) {
      m << "\n| candidate | LM score | p | share of excess misfit | probe value |\n|---|---|---|---|---|\n";
      for (const auto& s : it.scores) {
        const std::string& q = effect(s.effect).parameters.front().fit.name;
        m << "| " << s.effect << " | " << s.lm << " | " << s.p_value << " | " << s.explained << " | " << q << " = "
          << s.probe << after(law, q) << " |\n";
      }
    }
    for (const auto& d : it.tried) {
      m << "\nTried `" << d.effect << "`: chi2 " << it.before.chi2 << " -> " << d.fit.chi2 << ", LRT p " << d.lrt_p
        << ", delta BIC " << d.delta_bic << (d.accepted ? " (accepted by both)" : " (rejected)") << "; fitted";
      for (std::size_t k = 0; k < d.fit.parameters.size(); ++k)
        m << " " << d.fit.parameters[k].name << " = " << d.fit.values[k] << " +- " << d.fit.sigma[k]
          << after(law, d.fit.parameters[k].name) << (k + 1 < d.fit.parameters.size() ? "," : "");
      m << "\n";
      for (const auto& f : d.flags) m << "  - compensation flag: " << f << "\n";
    }
    m << "\n" << it.outcome << "\n";
  }
  io::write_atomically(dir + "/report.md", m.str());

  // Overlays: data, initial and final model.
  const auto a = p.predict(r.initial.all), b = p.predict(r.final.all);
  std::string o = io::csv_header({"channel", "t", "y", "sigma", "model_initial", "model_final"});
  for (std::size_t c = 0; c < p.data().channels.size(); ++c) {
    const auto& s = p.data().channels[c];
    for (std::size_t i = 0; i < s.t.size(); ++i)
      o += io::CsvRow(12).cells(s.channel, s.t[i], s.y[i], s.sigma[i], a[c][i], b[c][i]).str();
  }
  io::write_atomically(dir + "/overlay.csv", o);
}

}  // namespace gransph::discovery
