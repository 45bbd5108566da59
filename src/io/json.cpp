#include "gransph/io/json.hpp"

#include <cmath>
#include <cstdio>

namespace gransph::io {

std::string quote_escaped(std::string_view s, bool escape_del) {
  std::string o = "\"";
  o.reserve(s.size() + 2);
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\b':
        o += "\\b";
        break;
      case '\f':
        o += "\\f";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\r':
        o += "\\r";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (u < 0x20 || (escape_del && u == 0x7f)) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(u));
          o += buf;
        } else {
          o += ch;
        }
    }
  }
  return o + "\"";
}

std::string json_quote(std::string_view s) { return quote_escaped(s, false); }

std::string json_number(double x, int precision) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", precision, x);
  return buf;
}

void JsonWriter::element() {
  if (after_key_) {
    out_ += ": ";
    after_key_ = false;
    return;
  }
  if (!counts_.empty()) {
    if (counts_.back() > 0) out_ += ',';
    if (indent_ >= 0)
      out_ += '\n' + std::string(static_cast<std::size_t>(indent_), ' ');
    else if (counts_.back() > 0)
      out_ += ' ';
    ++counts_.back();
  }
  indent_ = -1;
}

void JsonWriter::close(char bracket) {
  if (indent_ >= 0) out_ += '\n' + std::string(static_cast<std::size_t>(indent_), ' ');
  indent_ = -1;
  out_ += bracket;
  counts_.pop_back();
}

JsonWriter& JsonWriter::begin_object() {
  element();
  out_ += '{';
  counts_.push_back(0);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  close('}');
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  element();
  out_ += '[';
  counts_.push_back(0);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  close(']');
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  element();
  out_ += json_quote(k);
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view s) {
  element();
  out_ += json_quote(s);
  return *this;
}

JsonWriter& JsonWriter::number(double x) {
  element();
  out_ += json_number(x, precision_);
  return *this;
}

JsonWriter& JsonWriter::integer(long long x) {
  element();
  out_ += std::to_string(x);
  return *this;
}

JsonWriter& JsonWriter::boolean(bool b) {
  element();
  out_ += b ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::null() {
  element();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::line(int indent) {
  indent_ = indent;
  return *this;
}

}  // namespace gransph::io
