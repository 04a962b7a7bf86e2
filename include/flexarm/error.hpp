#pragma once
/// @file Exception types thrown at flexarm's boundaries (config, solver), and how their
/// messages show text and numbers.
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexarm {

/// Base of every error flexarm throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a config file, a --set override, or a parameter out of its physical range.
/// The message names the file, line, column and dotted key where they are known.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A computation that double precision cannot carry out on these inputs: a factorisation or
/// an eigensolver that fails, or a result that fails its own round-off check, because the
/// model's scales (masses, stiffnesses, damping, gains) lie too many orders of magnitude apart.
/// It is bad input, as a ConfigError (flexsim exits with code 2, nothing written); the range
/// checks of docs/config.md ("Numerical range") refuse most such inputs by key first.
class NumericalError : public ConfigError {
 public:
  /// `stage`: what failed, e.g. "the modal basis: the eigensolver … failed".
  explicit NumericalError(const std::string& stage)
      : ConfigError(stage + " (the model's scales lie beyond what double precision resolves; docs/config.md, "
                            "\"Numerical range\")")
  {
  }
};

/// The integrator (or a consistent-initialisation solve) failed. Carries the simulated time.
class SolverError : public Error {
 public:
  SolverError(double t, const std::string& what) : Error(what), t_(t) {}
  [[nodiscard]] double time() const noexcept { return t_; }

 private:
  double t_;
};

/// Writing an output failed (disk full, an I/O error, a closed pipe): the message names the
/// file and the operating system's reason. flexsim exits with code 3, as for SolverError.
class WriteError : public Error {
 public:
  using Error::Error;
};

/// `text` as it may appear in a message: control characters (below 0x20, 0x7f and the C1
/// controls U+0080–U+009F) and bytes that are not UTF-8 are escaped (\n, \t, \x01, \xff, …;
/// UTF-8 text passes), and text longer than `max` bytes is cut there (before a character that
/// would cross it) with "… (N bytes)" appended, so a message is one line of bounded length.
[[nodiscard]] inline std::string printable(const std::string& text, std::size_t max = 200)
{
  std::string out;
  const std::size_t n = text.size() < max ? text.size() : max;
  const auto byte = [&](std::size_t i) { return i < text.size() ? static_cast<unsigned char>(text[i]) : 0u; };
  const auto escape = [&](unsigned c) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", c);
    out += hex;
  };
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = byte(i);
    if (c < 0x80) {
      if (c == '\n') out += "\\n";
      else if (c == '\t') out += "\\t";
      else if (c == '\r') out += "\\r";
      else if (c < 0x20 || c == 0x7f) escape(c);
      else out += char(c);
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, the range of its second byte (which
    // rules out overlong forms, surrogates and code points above U+10FFFF), then 0x80–0xbf.
    const std::size_t length = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    const unsigned low = c == 0xe0 ? 0xa0 : c == 0xf0 ? 0x90 : 0x80, high = c == 0xed ? 0x9f : c == 0xf4 ? 0x8f : 0xbf;
    bool valid = length > 0 && byte(i + 1) >= low && byte(i + 1) <= high;
    for (std::size_t k = 2; valid && k < length; ++k) valid = byte(i + k) >= 0x80 && byte(i + k) <= 0xbf;
    if (valid && c == 0xc2 && byte(i + 1) <= 0x9f) valid = false;  // a C1 control: escaped byte by byte
    if (!valid) {
      escape(c);
      ++i;
    } else if (i + length > n) {
      break;  // the cut: not inside a character
    } else {
      out.append(text, i, length);
      i += length;
    }
  }
  if (n < text.size()) out += "… (" + std::to_string(text.size()) + " bytes)";
  return out;
}

/// `value` as a message shows it: `digits` significant digits in %g form, so that it stays
/// readable at any magnitude (8.03e+295, not 296 digits; 1e-300, not 0.000000).
[[nodiscard]] inline std::string readable(double value, int digits = 9)
{
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

/// printf into a string, for messages: formatted("%.3g s", t). Checked by the compiler like
/// printf (the format attribute), and never truncated.
[[nodiscard, gnu::format(printf, 1, 2)]] inline std::string formatted(const char* format, ...)
{
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(size > 0 ? std::size_t(size) : 0, '\0');
  if (size > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

}  // namespace flexarm
