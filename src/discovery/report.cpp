#include "gransph/discovery/report.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "gransph/io/csv.hpp"
#include "gransph/io/files.hpp"
#include "gransph/io/json.hpp"

namespace gransph::discovery {

namespace {

/// Ten significant digits for every number of report.json.
constexpr int kJsonDigits = 10;

/// `profiles`: one per parameter (the final fit's), or none.
void fit_json(io::JsonWriter& j, const Fitted& f, const std::vector<ProfileInterval>& profiles = {}) {
  j.begin_object().key("chi2").number(f.chi2).key("parameters").begin_array();
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    j.begin_object().key("name").string(f.parameters[k].name).key("value").number(f.values[k]);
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
  j.key("consistent").boolean(d.consistent).key("windows").begin_array();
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
  j.line(2).key("added");
  strings_json(j, r.added);
  j.line(2).key("ambiguous");
  strings_json(j, r.ambiguous);
  j.line(2).key("separating_loading").string(r.separating_loading);
  j.line(2).key("separation_in_sigma").number(r.separation);
  j.line(2).key("model_evaluations").integer(r.evaluations);
  j.line(2).key("wall_time_s").number(r.wall_time);
  j.line(2).key("initial_fit");
  fit_json(j, r.initial);
  j.line(2).key("final_fit");
  fit_json(j, r.final, prof);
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
      j.key("accepted").boolean(d.accepted).key("fit");
      fit_json(j, d.fit);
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
  std::ostringstream m;
  m << std::setprecision(4);
  m << "# Discrepancy report: " << p.experiment().path << "\n\n";
  m << "Outcome: **" << r.outcome << "**";
  if (!r.added.empty()) {
    m << "; effects added:";
    for (const auto& a : r.added) m << " `" << a << "`";
  }
  m << ". " << r.evaluations << " model evaluations, " << r.wall_time << " s.\n\n";
  if (!r.ambiguous.empty()) {
    m << "Ambiguous pair: `" << r.ambiguous[0] << "` and `" << r.ambiguous[1] << "`. ";
    if (r.separating_loading.empty())
      m << "The experiment names no [[loadings]] to try for one that would separate them.\n\n";
    else
      m << "The loading that would separate them: " << r.separating_loading
        << " (their predictions differ there by up to " << r.separation << " sigma).\n\n";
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
    m << "| parameter | value | sigma | profile interval (delta chi2 = 1) |\n|---|---|---|---|\n";
    for (std::size_t k = 0; k < r.final.parameters.size(); ++k) {
      m << "| " << r.final.parameters[k].name << " | " << r.final.values[k]
        << (r.final.at_bound[k] ? " (at its bound)" : "") << " | " << r.final.sigma[k] << " | ";
      if (k < prof.size())  // six digits: the interval is often narrower than the value's fourth
        m << std::setprecision(6) << (prof[k].lower_open ? "(range end) " : "") << prof[k].lower << " .. "
          << prof[k].upper << (prof[k].upper_open ? " (range end)" : "") << std::setprecision(4);
      else
        m << "-";
      m << " |\n";
    }
  }
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    const auto& it = r.iterations[i];
    m << "\n## Iteration " << i + 1 << "\n\n";
    for (const auto& w : it.detection.windows)
      if (w.flagged)
        m << "- disagreement in window `" << w.window << "` (phase " << w.phase << ", channel "
          << (w.channel.empty() ? "all" : w.channel) << "): chi2 " << w.chi2 << " on " << w.dof << " dof, Holm p "
          << w.p_holm << ", mean residual " << w.mean_residual << " sigma, largest " << w.max_residual << " sigma\n";
    if (!it.scores.empty()) {
      m << "\n| candidate | LM score | p | share of excess misfit | probe value |\n|---|---|---|---|---|\n";
      for (const auto& s : it.scores)
        m << "| " << s.effect << " | " << s.lm << " | " << s.p_value << " | " << s.explained << " | " << s.probe
          << " |\n";
    }
    for (const auto& d : it.tried) {
      m << "\nTried `" << d.effect << "`: chi2 " << it.before.chi2 << " -> " << d.fit.chi2 << ", LRT p " << d.lrt_p
        << ", delta BIC " << d.delta_bic << (d.accepted ? " (accepted by both)" : " (rejected)") << "; fitted";
      for (std::size_t k = 0; k < d.fit.parameters.size(); ++k)
        m << " " << d.fit.parameters[k].name << " = " << d.fit.values[k] << " +- " << d.fit.sigma[k];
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
