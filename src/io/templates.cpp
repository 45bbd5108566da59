#include "gransph/io/templates.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <sstream>

#include "embedded_files.hpp"
#include "gransph/core/edit_distance.hpp"
#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/io/toml_reader.hpp"

namespace gransph::io {

namespace {

/// Where a template comes from: a shipped file and, for a material written inline in a case,
/// the name of its [[materials]] entry.
struct Source {
  TemplateKind kind;
  std::string_view entry = {};
  std::string_view use = "Check it with `gransph check FILE`, run it with `gransph run FILE`";  ///< a case's
};

const std::vector<Source>& sources() {
  static const std::vector<Source> s{
      {{"anand_gu", "the Anand-Gu granular law: SiC powder (Table 3, the text's mu_cv = 0.5)",
        "cases/materials/sic_text_mu_cv.toml", false}},
      {{"copper", "OFHC copper: Zerilli-Armstrong with a Mie-Grueneisen EOS (Table 5)", "cases/materials/copper.toml",
        false}},
      {{"zerilli_armstrong", "the Zerilli-Armstrong law (the copper above)", "cases/materials/copper.toml", false}},
      {{"johnson_cook", "the Johnson-Cook law: AISI 4340 steel", "cases/materials/steel_4340_johnson_cook.toml",
        false}},
      {{"von_mises", "perfectly plastic von Mises steel with a Mie-Grueneisen EOS (the Taylor bar's)",
        "cases/verification/taylor_bar.toml", false},
       "steel"},
      {{"elastic", "a linear elastic solid: Hampden steel (Table 2)", "cases/plate_impact/hampden_steel.toml", false}},
      {{"plate", "a case: the pressure-shear plate impact SS-9402 (Al2O3 powder between steel anvils)",
        "cases/plate_impact/ss9402.toml", true}},
      {{"cylinder", "a case: the thick-walled cylinder collapse of SiC powder, a 15 deg sector at 50 um",
        "cases/cylinder_collapse/sic.toml", true}},
      {{"point", "a material-point case: Al2O3 powder compacted in uniaxial strain, then sheared",
        "cases/point/al2o3_compaction.toml", true},
       {},
       "Run it with `gransph point FILE`"},
  };
  return s;
}

std::string_view embedded(std::string_view path) {
  for (std::size_t k = 0; k < detail::kEmbeddedFileCount; ++k)
    if (detail::kEmbeddedFiles[k].path == path) return detail::kEmbeddedFiles[k].text;
  throw std::logic_error("gransph init: " + std::string(path) + " is not embedded (CMakeLists.txt: GRANSPH_EMBEDDED)");
}

std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  std::istringstream in{std::string(text)};
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The comment lines a file opens with (its provenance notes), each as "#   text".
std::string leading_comments(std::string_view text) {
  std::string out;
  for (const auto& l : lines_of(text)) {
    if (!l.starts_with("#")) break;
    out += "#   " + l.substr(l.size() > 1 && l[1] == ' ' ? 2 : 1) + "\n";
  }
  return out;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") + 1 - b);
}

/// `key = value` padded so that the comments of a block line up.
std::string commented(const std::string& assignment, const std::string& comment) {
  constexpr std::size_t kColumn = 34;
  std::string out = assignment;
  out.append(out.size() < kColumn ? kColumn - out.size() : 1, ' ');
  return out + "# " + comment + "\n";
}

/// The material of a template source: a material file, or the [[materials]] entry of a case.
materials::Material material_of(const Source& s) {
  const std::string text(embedded(s.kind.source));
  if (s.entry.empty()) return read_material_text(text, std::string(s.kind.source), std::string(s.kind.name));
  const toml::value root = parse_text(text, std::string(s.kind.source));
  for (const auto& m : toml::find(root, "materials").as_array())
    if (toml::find<std::string>(m, "name") == s.entry) {
      std::ostringstream one;
      one << m;
      return read_material_text(one.str(), std::string(s.kind.source), std::string(s.entry));
    }
  throw std::logic_error("gransph init: no material " + std::string(s.entry) + " in " + std::string(s.kind.source));
}

/// The value of a `file = "..."` line, or "" for any other line.
std::string file_value(const std::string& line) {
  const std::string t = trim(line);
  if (!t.starts_with("file")) return {};
  const auto eq = t.find('=');
  if (eq == std::string::npos || trim(t.substr(4, eq - 4)) != "") return {};
  const auto q0 = t.find('"', eq), q1 = q0 == std::string::npos ? q0 : t.find('"', q0 + 1);
  if (q1 == std::string::npos) return {};
  return t.substr(q0 + 1, q1 - q0 - 1);
}

/// A shipped case with each material table's `file = "..."` replaced by the file's keys.
std::string inline_materials(const Source& s) {
  const std::string_view text = embedded(s.kind.source);
  const std::filesystem::path dir = std::filesystem::path(s.kind.source).parent_path();
  std::string out, table, name;
  for (const auto& line : lines_of(text)) {
    const std::string t = trim(line);
    if (t.starts_with("[["))
      table = t.substr(0, t.find("]]") + 2), name.clear();
    else if (t.starts_with("["))
      table = t.substr(0, t.find(']') + 1), name.clear();
    if ((table == "[[materials]]" || table == "[material]") && t.starts_with("name")) {
      const auto q0 = t.find('"');
      name = q0 == std::string::npos ? "" : t.substr(q0 + 1, t.find('"', q0 + 1) - q0 - 1);
    }
    const std::string file = (table == "[[materials]]" || table == "[material]") ? file_value(line) : "";
    if (file.empty()) {
      out += line + "\n";
      continue;
    }
    const std::string path = (dir / file).lexically_normal().generic_string();
    const std::string_view mtext = embedded(path);
    out += "# The material file " + path + ", written inline; its notes:\n" + leading_comments(mtext);
    out += material_keys_toml(read_material_text(std::string(mtext), path, name.empty() ? "material" : name));
  }
  return out;
}

}  // namespace

std::string toml_float(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  // 4.15e+11 -> 4.15e11, 1e-05 -> 1e-5: the exponent as one would write it.
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::string mant = s.substr(0, e), exp = s.substr(e + 1);
    const bool neg = !exp.empty() && exp[0] == '-';
    if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) exp.erase(0, 1);
    exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
    return mant + "e" + (neg ? "-" : "") + exp;
  }
  if (s.find_first_of(".ni") == std::string::npos) s += ".0";  // 3210 -> 3210.0 (a float in TOML)
  return s;
}

std::string material_keys_toml(const materials::Material& m) {
  const std::string model = m.model_name();
  std::string out = commented("model = \"" + model + "\"", "the law (gransph laws lists every law's keys)");
  bool eos_written = false;
  for (const auto& p : materials::law_parameters(model)) {
    const std::string key = p.table.empty() ? std::string(p.name) : std::string(p.table) + "." + std::string(p.name);
    double v = 0.0;
    try {
      v = materials::get_parameter(m, key);
    } catch (const InputError&) {
      continue;  // an [eos] key of a law whose EOS is optional and not given
    }
    if (!p.table.empty() && !eos_written) {
      out += commented(std::string(p.table) + ".model = \"mie_gruneisen\"", "the equation of state of the pressure");
      eos_written = true;
    }
    const std::string unit = p.unit.empty() ? "1" : std::string(p.unit);
    out +=
        commented(key + " = " + toml_float(v), "[" + unit + "] " + p.range.text() + "; " + std::string(p.description) +
                                                   (p.need == materials::Need::optional ? " (optional)" : ""));
  }
  return out;
}

const std::vector<TemplateKind>& template_kinds() {
  static const std::vector<TemplateKind> k = [] {
    std::vector<TemplateKind> out;
    for (const auto& s : sources()) out.push_back(s.kind);
    return out;
  }();
  return k;
}

std::string template_text(std::string_view name) {
  const auto& all = sources();
  const auto it = std::find_if(all.begin(), all.end(), [&](const Source& s) { return s.kind.name == name; });
  if (it == all.end()) {
    std::string names, nearest;
    std::size_t best = 3;
    for (const auto& s : all) {
      names += (names.empty() ? "" : ", ") + std::string(s.kind.name);
      if (const auto d = edit_distance(s.kind.name, name); d < best) best = d, nearest = s.kind.name;
    }
    throw InputError("no template '" + std::string(name) + "'" +
                     (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") + "; the templates: " + names);
  }
  const Source& s = *it;
  const std::string head = "# Written by `gransph init " + std::string(s.kind.name) +
                           "` (gransph " GRANSPH_VERSION "):\n# " + std::string(s.kind.what) + ".\n";
  if (s.kind.is_case)
    return head + "# The shipped case " + std::string(s.kind.source) +
           " with its material files written inline, each\n# material key with its SI unit, range and meaning, "
           "so that this file stands alone.\n# " +
           std::string(s.use) + "; every key: cases/README.md, \"Case-file reference\".\n\n" + inline_materials(s);
  const std::string_view text = embedded(s.kind.source);
  return head +
         "# A material file: every key of its law with its SI unit, range and meaning. The values are\n# those of " +
         std::string(s.kind.source) + (s.entry.empty() ? "" : " (its material \"" + std::string(s.entry) + "\")") +
         (s.entry.empty() ? ", whose notes say:\n" + leading_comments(text) : std::string(".\n")) +
         "# A case uses it as  [[materials]] name = \"...\", file = \"THIS_FILE.toml\" (relative to the case).\n" +
         material_keys_toml(material_of(s));
}

}  // namespace gransph::io
