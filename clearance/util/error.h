#pragma once
// Error types shared by the core and its adapters.

#include <stdexcept>
#include <string>

namespace clearance {

/// Bad user input (campaign file, CLI argument, model definition). The message names the file,
/// line and column (when known), the field and what was expected. The CLI maps it to exit code 2.
/// std::invalid_argument thrown by core code is treated the same way.
class InputError : public std::invalid_argument {
 public:
  /// Builds "FILE:LINE:COL: FIELD: MESSAGE" (omitting the parts that are empty or zero).
  InputError(const std::string& file, int line, int column, const std::string& field,
             const std::string& message)
      : std::invalid_argument(Format(file, line, column, field, message)),
        file_(file), line_(line), column_(column), field_(field) {}
  /// A location-free input error.
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}

  /// Source file of the offending input ("" when not from a file).
  const std::string& file() const { return file_; }
  /// 1-based line, 0 when unknown.
  int line() const { return line_; }
  /// 1-based column, 0 when unknown.
  int column() const { return column_; }
  /// Dotted path of the offending field, e.g. "stages[2].settings.resolution".
  const std::string& field() const { return field_; }

 private:
  static std::string Format(const std::string& file, int line, int column,
                            const std::string& field, const std::string& message) {
    std::string s;
    if (!file.empty()) s += file;
    if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
    if (!s.empty()) s += ": ";
    if (!field.empty()) s += field + ": ";
    return s + message;
  }
  std::string file_;
  int line_ = 0;
  int column_ = 0;
  std::string field_;
};

}  // namespace clearance
