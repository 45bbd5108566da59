// The JSON writer: escaping, numbers and layout, each against the exact text expected.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "gransph/io/json.hpp"
#include "gransph/io/toml_writer.hpp"

using namespace gransph;

TEST_CASE("json_quote escapes the quote, the backslash and every control character, nothing else") {
  CHECK(io::json_quote("") == "\"\"");
  CHECK(io::json_quote("plain") == "\"plain\"");
  CHECK(io::json_quote("say \"hi\"") == "\"say \\\"hi\\\"\"");
  CHECK(io::json_quote("C:\\runs\\a") == "\"C:\\\\runs\\\\a\"");
  // The five with a short form, then the rest of U+0000-U+001F as \u00XX (lower-case hex).
  CHECK(io::json_quote("\b\f\n\r\t") == "\"\\b\\f\\n\\r\\t\"");
  CHECK(io::json_quote(std::string("a\0b", 3)) == "\"a\\u0000b\"");
  CHECK(io::json_quote("\x01\x1f") == "\"\\u0001\\u001f\"");
  // DEL and the slash need no escape in JSON.
  CHECK(io::json_quote("\x7f/") == "\"\x7f/\"");
  // Non-ASCII: UTF-8 bytes pass through unchanged (JSON text is UTF-8).
  CHECK(io::json_quote("\xce\xb7 = \xe2\x80\x93 \xf0\x9f\x98\x80") == "\"\xce\xb7 = \xe2\x80\x93 \xf0\x9f\x98\x80\"");
}

TEST_CASE("json_number is %.<precision>g, null when not finite, and %.17g reads back exactly") {
  CHECK(io::json_number(0.1, 6) == "0.1");
  CHECK(io::json_number(1.0 / 3.0, 6) == "0.333333");
  CHECK(io::json_number(1.0 / 3.0, 12) == "0.333333333333");
  CHECK(io::json_number(2.5e-10, 10) == "2.5e-10");
  CHECK(io::json_number(300.0, 10) == "300");
  CHECK(io::json_number(-0.0, 6) == "-0");
  CHECK(io::json_number(1e21, 6) == "1e+21");
  CHECK(io::json_number(std::numeric_limits<double>::infinity(), 6) == "null");
  CHECK(io::json_number(-std::numeric_limits<double>::infinity(), 6) == "null");
  CHECK(io::json_number(std::numeric_limits<double>::quiet_NaN(), 6) == "null");
  // Round trip at 17 digits: the text reads back as the same double, bit for bit.
  for (const double x : {0.1, 1.0 / 3.0, 6.02214076e23, 4.9e-324, std::numeric_limits<double>::max(),
                         -2.2250738585072014e-308, 1e-10 + 1e-26}) {
    const std::string s = io::json_number(x, 17);
    CHECK(std::strtod(s.c_str(), nullptr) == x);
  }
}

TEST_CASE("JsonWriter: inline containers, new lines where asked, keys, literals") {
  io::JsonWriter w(6);
  w.begin_object();
  w.line(2).key("name").string("a\"b");
  w.line(2).key("n").integer(-42);
  w.line(2).key("x").number(1.0 / 3.0);
  w.line(2).key("bad").number(std::nan(""));
  w.line(2).key("list").begin_array().integer(1).boolean(true).boolean(false).null().end_array();
  w.line(2).key("empty").begin_array().end_array();
  w.line(2).key("inner").begin_object().key("k").number(2.0).key("l").begin_object().end_object().end_object();
  w.line(2).key("rows").begin_array();
  w.line(4).begin_object().key("a").integer(1).end_object();
  w.line(4).begin_object().key("a").integer(2).end_object();
  w.line(2).end_array();
  w.line(0).end_object();
  CHECK(w.str() ==
        "{\n"
        "  \"name\": \"a\\\"b\",\n"
        "  \"n\": -42,\n"
        "  \"x\": 0.333333,\n"
        "  \"bad\": null,\n"
        "  \"list\": [1, true, false, null],\n"
        "  \"empty\": [],\n"
        "  \"inner\": {\"k\": 2, \"l\": {}},\n"
        "  \"rows\": [\n"
        "    {\"a\": 1},\n"
        "    {\"a\": 2}\n"
        "  ]\n"
        "}");
}

TEST_CASE("JsonWriter: an empty array closed on its own line, keys escaped like strings") {
  io::JsonWriter w(10);
  w.begin_object().key("q\"").begin_array().line(2).end_array().end_object();
  CHECK(w.str() == "{\"q\\\"\": [\n  ]}");
}

TEST_CASE("toml_quote is TOML's basic string: its escapes, DEL escaped too, UTF-8 unchanged") {
  CHECK(io::toml_quote("sic") == "\"sic\"");
  CHECK(io::toml_quote("a\"b\\c") == "\"a\\\"b\\\\c\"");
  CHECK(io::toml_quote("\b\t\n\f\r") == "\"\\b\\t\\n\\f\\r\"");
  CHECK(io::toml_quote("\x01\x1f\x7f") == "\"\\u0001\\u001f\\u007f\"");
  CHECK(io::toml_quote("\xce\xb7") == "\"\xce\xb7\"");
}
