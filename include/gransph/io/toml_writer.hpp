#pragma once
// Text for the TOML files gransph writes (setup.toml): TOML's quoting is JSON's with DEL escaped
// too (io::quote_escaped).
#include <string>
#include <string_view>

namespace gransph::io {

/// `s` as a TOML basic string, quotes included: " and \ escaped, \b \t \n \f \r by their short
/// forms, the other control characters (U+0000-U+001F, U+007F) as \u00XX; UTF-8 unchanged.
std::string toml_quote(std::string_view s);

}  // namespace gransph::io
