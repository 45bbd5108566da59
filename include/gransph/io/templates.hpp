#pragma once
// `gransph init KIND`: a complete, commented material file or case file to start from, every
// key with its SI unit, range and meaning. The templates are the shipped files (carried in the
// program as text): a material template is its law's parameter table filled with a shipped
// material's values; a case template is a shipped case with each material file written inline,
// so the file it prints stands alone wherever it is saved.
#include <string>
#include <string_view>
#include <vector>

#include "gransph/materials/material.hpp"

namespace gransph::io {

/// One template `gransph init` knows: its name, what it is, the shipped file it comes from.
struct TemplateKind {
  std::string_view name;
  std::string_view what;
  std::string_view source;  ///< repository path of the shipped file
  bool is_case;             ///< a case file (else a material file)
};

/// Every template, in the order `gransph init` lists them.
const std::vector<TemplateKind>& template_kinds();

/// The text of the template `name`; InputError naming the nearest name for an unknown one.
std::string template_text(std::string_view name);

/// A material's keys as TOML lines, the law's table in order: `model`, then each parameter
/// (an [eos] one as eos.<key>, when the law has its EOS) = its value in `m`, commented with its
/// unit, range and meaning, optional ones marked. Values are written so that they read back to
/// the same double.
std::string material_keys_toml(const materials::Material& m);

/// A double in TOML that reads back to the same value: the shortest round-trip digits, always
/// with a '.' or an exponent ("3210.0", "4.15e11", "1e-13").
std::string toml_float(double x);

}  // namespace gransph::io
