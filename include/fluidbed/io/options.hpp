// Command-line options for the example drivers: every option is declared with its unit,
// default and allowed range; unknown options, missing values and malformed numbers are
// rejected with a message (never read as 0). `--help` lists them.
#pragma once

#include <fluidbed/core/error.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fluidbed::io {

class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Options {
 public:
  explicit Options(std::string program, std::string summary) : program_(std::move(program)), summary_(std::move(summary)) {}

  // A real-valued option with unit and closed range [lo, hi].
  void add_real(const std::string& name, double default_value, const std::string& unit, const std::string& help,
                double lo = -std::numeric_limits<double>::infinity(), double hi = std::numeric_limits<double>::infinity()) {
    declare(name, Kind::Real, format(default_value), unit, help, lo, hi);
  }
  void add_int(const std::string& name, long long default_value, const std::string& help, long long lo = 0,
               long long hi = std::numeric_limits<long long>::max()) {
    declare(name, Kind::Int, std::to_string(default_value), "", help, double(lo), double(hi));
  }
  void add_string(const std::string& name, const std::string& default_value, const std::string& help,
                  std::vector<std::string> choices = {}) {
    declare(name, Kind::String, default_value, "", help, 0, 0);
    specs_[name].choices = std::move(choices);
  }
  void add_flag(const std::string& name, const std::string& help) { declare(name, Kind::Flag, "false", "", help, 0, 0); }

  // Returns false when --help was given (the help text is in help()). Throws OptionError.
  bool parse(int argc, const char* const* argv) {
    for (int i = 1; i < argc; ++i) {
      std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") return false;
      if (arg.rfind("--", 0) != 0) throw OptionError("unexpected argument '" + arg + "' (options start with --; see --help)");
      std::string name = arg.substr(2), value;
      const auto eq = name.find('=');
      bool inline_value = eq != std::string::npos;
      if (inline_value) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      auto it = specs_.find(name);
      if (it == specs_.end()) throw OptionError("unknown option '--" + name + "' (see --help)");
      Spec& spec = it->second;
      if (spec.kind == Kind::Flag) {
        if (inline_value) throw OptionError("option '--" + name + "' takes no value");
        spec.value = "true";
        spec.given = true;
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argc) throw OptionError("option '--" + name + "' needs a value");
        value = argv[++i];
      }
      check_value(name, spec, value);
      spec.value = value;
      spec.given = true;
    }
    return true;
  }

  double real(const std::string& name) const { return std::strtod(get(name, Kind::Real).value.c_str(), nullptr); }
  long long integer(const std::string& name) const { return std::strtoll(get(name, Kind::Int).value.c_str(), nullptr, 10); }
  const std::string& string(const std::string& name) const { return get(name, Kind::String).value; }
  bool flag(const std::string& name) const { return get(name, Kind::Flag).value == "true"; }
  bool given(const std::string& name) const { return find(name).given; }

  std::string help() const {
    std::ostringstream out;
    out << "usage: " << program_ << " [options]\n" << summary_ << "\n\noptions:\n";
    for (const auto& name : order_) {
      const Spec& s = specs_.at(name);
      out << "  --" << name;
      if (s.kind != Kind::Flag) out << " <" << kind_name(s.kind) << ">";
      out << "\n      " << s.help;
      if (!s.unit.empty()) out << " [" << s.unit << "]";
      if (s.kind != Kind::Flag) out << " (default " << s.value << ")";
      if (s.kind == Kind::Real || s.kind == Kind::Int) out << ", range " << range(s);
      if (!s.choices.empty()) {
        out << ", one of:";
        for (const auto& c : s.choices) out << " " << c;
      }
      out << "\n";
    }
    out << "  --help\n      print this text\n";
    return out.str();
  }

  // name=value for every option, for summaries.
  std::vector<std::pair<std::string, std::string>> values() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& name : order_) out.emplace_back(name, specs_.at(name).value);
    return out;
  }

 private:
  enum class Kind { Real, Int, String, Flag };
  struct Spec {
    Kind kind;
    std::string value, unit, help;
    double lo, hi;
    std::vector<std::string> choices;
    bool given = false;
  };
  static const char* kind_name(Kind k) {
    switch (k) {
      case Kind::Real: return "number";
      case Kind::Int: return "integer";
      case Kind::String: return "text";
      default: return "";
    }
  }
  static std::string format(double v) {
    std::ostringstream out;
    out.precision(12);
    out << v;
    return out.str();
  }
  static std::string range(const Spec& s) {
    return "[" + (std::isinf(s.lo) ? std::string("-inf") : format(s.lo)) + ", " +
           (std::isinf(s.hi) ? std::string("inf") : format(s.hi)) + "]";
  }
  void declare(const std::string& name, Kind kind, const std::string& value, const std::string& unit,
               const std::string& help, double lo, double hi) {
    if (specs_.count(name)) throw std::logic_error("option declared twice: " + name);
    specs_[name] = Spec{kind, value, unit, help, lo, hi, {}, false};
    order_.push_back(name);
  }
  void check_value(const std::string& name, const Spec& spec, const std::string& value) const {
    if (spec.kind == Kind::String) {
      if (!spec.choices.empty()) {
        for (const auto& c : spec.choices)
          if (c == value) return;
        std::string list;
        for (const auto& c : spec.choices) list += " " + c;
        throw OptionError("option '--" + name + "' = '" + value + "': allowed values are" + list);
      }
      return;
    }
    if (value.empty()) throw OptionError("option '--" + name + "' needs a value");
    errno = 0;
    char* end = nullptr;
    double number;
    if (spec.kind == Kind::Int) {
      const long long v = std::strtoll(value.c_str(), &end, 10);
      number = double(v);
    } else {
      number = std::strtod(value.c_str(), &end);
    }
    if (end == value.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(number))
      throw OptionError("option '--" + name + "' = '" + value + "' is not a valid " + kind_name(spec.kind));
    if (number < spec.lo || number > spec.hi)
      throw OptionError("option '--" + name + "' = " + value + " is outside the allowed range " + range(spec) +
                        (spec.unit.empty() ? "" : " [" + spec.unit + "]"));
  }
  const Spec& find(const std::string& name) const {
    auto it = specs_.find(name);
    if (it == specs_.end()) throw std::logic_error("option not declared: " + name);
    return it->second;
  }
  const Spec& get(const std::string& name, Kind kind) const {
    const Spec& s = find(name);
    if (s.kind != kind) throw std::logic_error("option read with the wrong type: " + name);
    return s;
  }
  std::string program_, summary_;
  std::map<std::string, Spec> specs_;
  std::vector<std::string> order_;
};

}  // namespace fluidbed::io
