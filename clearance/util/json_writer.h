#pragma once
// A small streaming JSON text writer for summaries produced by the core (which does not link a
// JSON library). Non-finite numbers are written as null.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace clearance {

/// Builds one JSON value as text. Usage: JsonWriter w; w.BeginObject(); w.Key("n"); w.Int(3); ...
class JsonWriter {
 public:
  /// Starts an object ({).
  JsonWriter& BeginObject() { Sep(); out_ += '{'; first_.push_back(true); return *this; }
  /// Ends an object (}).
  JsonWriter& EndObject() { out_ += '}'; first_.pop_back(); return *this; }
  /// Starts an array ([).
  JsonWriter& BeginArray() { Sep(); out_ += '['; first_.push_back(true); return *this; }
  /// Ends an array (]).
  JsonWriter& EndArray() { out_ += ']'; first_.pop_back(); return *this; }
  /// Writes an object key; the next value belongs to it.
  JsonWriter& Key(const std::string& k) { Sep(); Quote(k); out_ += ':'; after_key_ = true; return *this; }
  /// Writes a number (null when not finite), shortest round-trip form.
  JsonWriter& Number(double v) {
    Sep();
    if (!std::isfinite(v)) { out_ += "null"; return *this; }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    double back = 0;
    for (int prec = 6; prec <= 17; ++prec) {  // shortest representation that round-trips
      std::snprintf(buf, sizeof buf, "%.*g", prec, v);
      std::sscanf(buf, "%lf", &back);
      if (back == v) break;
    }
    out_ += buf;
    return *this;
  }
  /// Writes an integer.
  JsonWriter& Int(long long v) { Sep(); out_ += std::to_string(v); return *this; }
  /// Writes a boolean.
  JsonWriter& Bool(bool v) { Sep(); out_ += v ? "true" : "false"; return *this; }
  /// Writes a string (escaped).
  JsonWriter& String(const std::string& s) { Sep(); Quote(s); return *this; }
  /// Writes null.
  JsonWriter& Null() { Sep(); out_ += "null"; return *this; }
  /// Writes pre-formatted JSON text as a value (caller guarantees validity).
  JsonWriter& Raw(const std::string& json) { Sep(); out_ += json; return *this; }
  /// Writes an array of numbers.
  JsonWriter& Numbers(const std::vector<double>& v) {
    BeginArray();
    for (double x : v) Number(x);
    return EndArray();
  }
  /// Writes an array of strings.
  JsonWriter& Strings(const std::vector<std::string>& v) {
    BeginArray();
    for (const auto& x : v) String(x);
    return EndArray();
  }
  /// The text written so far.
  const std::string& str() const { return out_; }

 private:
  void Sep() {
    if (after_key_) { after_key_ = false; return; }
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
    }
  }
  void Quote(const std::string& s) {
    out_ += '"';
    for (unsigned char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\r': out_ += "\\r"; break;
        case '\t': out_ += "\\t"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out_ += buf;
          } else {
            out_ += static_cast<char>(c);
          }
      }
    }
    out_ += '"';
  }
  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace clearance
