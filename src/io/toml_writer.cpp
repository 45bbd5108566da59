#include "gransph/io/toml_writer.hpp"

#include "gransph/io/json.hpp"

namespace gransph::io {

std::string toml_quote(std::string_view s) { return quote_escaped(s, true); }

}  // namespace gransph::io
